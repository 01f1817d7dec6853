"""Thin adapter: rule `modal`."""
from replication.settings import stage_settings
from replication.stages import modal
from replication.tables import write_table

p = snakemake.params  # noqa: F821
cfg = stage_settings(p)
tables = modal.compute(cfg)
for name in ("quantities", "coefficients", "beam"):
    write_table(tables[name], snakemake.output[name])  # noqa: F821
with open(snakemake.log[0], "w") as fh:  # noqa: F821
    fh.write(f"modal: {len(tables['quantities'])} quantities, {len(tables['coefficients'])} coefficient rows\n")
