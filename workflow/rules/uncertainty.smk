rule uncertainty:
    """Relative errors of the 64 corner plants and the W_m cover check (Fig. 6, Eq. 38)."""
    input:
        parameters="results/plants/parameters.csv",
        code=code_inputs("uncertainty"),
    output:
        quantities="results/uncertainty/quantities.csv",
        envelope="results/uncertainty/envelope.csv",
        violations="results/uncertainty/violations.csv",
        figure="results/uncertainty/figure.csv",
    params:
        readings=config["readings"],
        model=config["model"],
        grid=config["grid"],
        weights=config["weights"],
    log:
        "results/logs/uncertainty.log",
    benchmark:
        "results/benchmarks/uncertainty.tsv"
    priority: 10
    script:
        "../scripts/uncertainty.py"
