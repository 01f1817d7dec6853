"""Thin adapter: rule `redesign`."""
from replication.settings import stage_settings
from replication.stages import redesign
from replication.tables import write_json, write_tables

cfg = stage_settings(snakemake.params)  # noqa: F821
tables = redesign.compute(cfg)
out = snakemake.output  # noqa: F821
write_tables({k: v for k, v in tables.items() if k != "controller"},
             {k: v for k, v in out.items() if k != "controller"})
write_json(tables["controller"], out.controller)
open(snakemake.log[0], "w").write(f"redesign: {len(tables['summary'])} summary rows\n")  # noqa: F821
