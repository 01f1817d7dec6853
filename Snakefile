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
include: "workflow/rules/redesign.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/claims.smk"
include: "workflow/rules/report.smk"


def every_output():
    """Every file a rule writes (wildcard outputs through the rules that gather them): all of
    them are targets, so a deleted or failed table is rebuilt, never left out of a run that
    reports success."""
    files = []
    for r in workflow.rules:
        if r.name != "all":
            files += [str(f) for f in r.output if not r.wildcard_names]
    return sorted(set(files))


rule all:
    input:
        "report/index.html",
        every_output(),
