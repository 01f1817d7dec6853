"""Thin adapter: rule `timeresp`."""
from replication.settings import stage_settings
from replication.stages import timeresp
from replication.tables import read_table, write_tables

p, inp = snakemake.params, snakemake.input  # noqa: F821
cfg = stage_settings(p)
tables = timeresp.compute(cfg, read_table(inp.parameters), read_table(inp.coefficients))
write_tables(tables, snakemake.output)  # noqa: F821
open(snakemake.log[0], "w").write(f"timeresp: {len(tables['quantities'])} quantities\n")  # noqa: F821
