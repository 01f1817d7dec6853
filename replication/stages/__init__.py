"""Pipeline stages: each ``compute(...)`` returns the tables of one stage.

Stages do no file I/O; the workflow scripts read their inputs and write the
returned tables. Every stage writes a long ``quantities`` table with the columns
of :data:`replication.tables.QUANTITY_COLUMNS`, which the claims stage reads.
"""

#: Stages that exist. A registry entry naming another stage is `pending`.
AVAILABLE = ("modal", "plants", "uncertainty", "controllers", "stability", "rootlocus", "mu",
             "timeresp", "pid", "synthesis")
