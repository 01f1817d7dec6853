"""Thin adapter: rule `montecarlo_gather`."""
from replication.stages import montecarlo
from replication.tables import read_table, write_table

summary = montecarlo.summarize([read_table(f) for f in snakemake.input.chunks])  # noqa: F821
write_table(summary, snakemake.output.summary)  # noqa: F821
open(snakemake.log[0], "w").write(f"montecarlo: {len(summary)} rows\n")  # noqa: F821
