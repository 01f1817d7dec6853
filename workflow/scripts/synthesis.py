"""Thin adapter: rule `synthesis`."""
from replication.settings import stage_settings
from replication.stages import synthesis
from replication.tables import read_table, write_tables

p = snakemake.params  # noqa: F821
cfg = stage_settings(p)
tables = synthesis.compute(cfg, read_table(snakemake.input.parameters))  # noqa: F821
write_tables(tables, snakemake.output)  # noqa: F821
open(snakemake.log[0], "w").write(f"synthesis: {len(tables['quantities'])} quantities\n")  # noqa: F821
