"""Thin adapter: rule `montecarlo_chunk`."""
from replication.settings import stage_settings
from replication.stages import montecarlo
from replication.tables import read_table, state_space_from_table, write_table

p, inp = snakemake.params, snakemake.input  # noqa: F821
cfg = stage_settings(p)
ctrl = read_table(inp.controller, dtype={"value": str})
ours = state_space_from_table(ctrl) if len(ctrl) else None
df = montecarlo.compute_chunk(cfg, read_table(inp.parameters), read_table(inp.coefficients), ours,
                              int(snakemake.wildcards.chunk))  # noqa: F821
write_table(df, snakemake.output.chunk)  # noqa: F821
open(snakemake.log[0], "w").write(f"montecarlo chunk {snakemake.wildcards.chunk}: {len(df)} rows\n")  # noqa: F821
