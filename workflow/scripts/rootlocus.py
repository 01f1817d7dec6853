"""Thin adapter: rule `rootlocus`."""
from replication.config import validate_config
from replication.stages import rootlocus
from replication.tables import read_table, write_tables

cfg = validate_config({"readings": dict(snakemake.params.readings)})  # noqa: F821
tables = rootlocus.compute(cfg, read_table(snakemake.input.parameters))  # noqa: F821
write_tables(tables, snakemake.output)  # noqa: F821
open(snakemake.log[0], "w").write(f"rootlocus: {len(tables['quantities'])} quantities\n")  # noqa: F821
