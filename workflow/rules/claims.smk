from replication.stages import AVAILABLE


rule claims:
    """Every registry claim beside its replicated value, with a computed status."""
    input:
        registry=REGISTRY,
        quantities=expand("results/{stage}/quantities.csv", stage=AVAILABLE),
        code=code_inputs("claims"),
    output:
        claims="results/claims.csv",
        verdicts="results/verdicts.csv",
    params:
        stages=list(AVAILABLE),
        comparison=config["comparison"],
        readings=config["readings"],
    log:
        "results/logs/claims.log",
    benchmark:
        "results/benchmarks/claims.tsv"
    script:
        "../scripts/claims.py"
