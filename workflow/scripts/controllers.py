"""Thin adapter: rule `controllers`."""
from replication.settings import stage_settings
from replication.stages import controllers
from replication.tables import write_tables

p = snakemake.params  # noqa: F821
cfg = stage_settings(p)
tables = controllers.compute(cfg)
write_tables(tables, snakemake.output)  # noqa: F821
open(snakemake.log[0], "w").write(f"controllers: {len(tables['quantities'])} quantities\n")  # noqa: F821
