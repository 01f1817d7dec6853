"""Thin adapter: rule `realbox`."""
from replication.settings import stage_settings
from replication.stages import realbox
from replication.tables import read_table, write_tables

inp = snakemake.input  # noqa: F821
cfg = stage_settings(snakemake.params)  # noqa: F821
tables = realbox.compute(cfg, read_table(inp.parameters), read_table(inp.coefficients))
write_tables(tables, snakemake.output)  # noqa: F821
open(snakemake.log[0], "w").write(f"realbox: {len(tables['quantities'])} quantities\n")  # noqa: F821
