"""Thin adapter: rule `claims`."""
from replication.claims.evaluate import evaluate_claims, merge_extensions, verdicts
from replication.claims.readings import baseline
from replication.claims.registry import load_registry
from replication.stages import EXTENDS
from replication.tables import read_quantities, write_table

p = snakemake.params  # noqa: F821
quantities = {stage: read_quantities(path) for stage, path in zip(p.stages, snakemake.input.quantities)}  # noqa: F821
quantities = merge_extensions(quantities, EXTENDS)
claims = evaluate_claims(load_registry(snakemake.input.registry), quantities, p.comparison["rel_tol"])  # noqa: F821
write_table(claims, snakemake.output.claims)  # noqa: F821
write_table(verdicts(claims, baseline(p.readings)), snakemake.output.verdicts)  # noqa: F821
with open(snakemake.log[0], "w") as fh:  # noqa: F821
    fh.write(f"claims: {len(claims)} rows\n")
