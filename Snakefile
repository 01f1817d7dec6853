# Replication workflow: one rule per stage, tables under results/, figures under
# figures/, the report under report/. Run it with `replicate` (see README).
from snakemake.utils import min_version

min_version("9.0")


configfile: "config/config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/modal.smk"
include: "workflow/rules/plants.smk"
include: "workflow/rules/uncertainty.smk"
include: "workflow/rules/controllers.smk"
include: "workflow/rules/montecarlo.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/claims.smk"
include: "workflow/rules/report.smk"


rule all:
    input:
        "report/index.html",
