"""Thin adapter: rule `uncertainty`."""
from replication.settings import stage_settings
from replication.claims.readings import PLANT_AXES
from replication.stages import uncertainty
from replication.tables import read_table, write_table

p = snakemake.params  # noqa: F821
cfg = stage_settings(p)
parameters = read_table(snakemake.input.parameters, dtype={a: str for a in PLANT_AXES})  # noqa: F821
tables = uncertainty.compute(cfg, parameters)
for name in ("quantities", "envelope", "violations", "figure"):
    write_table(tables[name], snakemake.output[name])  # noqa: F821
with open(snakemake.log[0], "w") as fh:  # noqa: F821
    fh.write(f"uncertainty: {len(tables['quantities'])} quantities\n")
