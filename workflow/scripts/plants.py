"""Thin adapter: rule `plants`."""
from replication.settings import stage_settings
from replication.claims.readings import MODAL_AXES
from replication.stages import plants
from replication.tables import read_table, write_table

p = snakemake.params  # noqa: F821
cfg = stage_settings(p)
coefficients = read_table(snakemake.input.coefficients, dtype={a: str for a in MODAL_AXES})  # noqa: F821
tables = plants.compute(cfg, coefficients)
for name in ("quantities", "parameters", "poles"):
    write_table(tables[name], snakemake.output[name])  # noqa: F821
with open(snakemake.log[0], "w") as fh:  # noqa: F821
    fh.write(f"plants: {len(tables['quantities'])} quantities, {len(tables['parameters'])} plant rows\n")
