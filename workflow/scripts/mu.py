"""Thin adapter: rule `mu`."""
from replication.settings import stage_settings
from replication.stages import mu
from replication.tables import read_table, state_space_from_table, write_tables

p, inp = snakemake.params, snakemake.input  # noqa: F821
cfg = stage_settings(p)
ctrl = read_table(inp.controller, dtype={"value": str})
ours = state_space_from_table(ctrl) if len(ctrl) else None
tables = mu.compute(cfg, read_table(inp.parameters), read_table(inp.coefficients), ours=ours)
write_tables(tables, snakemake.output)  # noqa: F821
open(snakemake.log[0], "w").write(f"mu: {len(tables['quantities'])} quantities\n")  # noqa: F821
