rule plants:
    """Nominal plant G(s) (Eq. 41), its poles and the corner plants of Eq. 37."""
    input:
        coefficients="results/modal/coefficients.csv",
        code=code_inputs("plants"),
    output:
        quantities="results/plants/quantities.csv",
        parameters="results/plants/parameters.csv",
        poles="results/plants/poles.csv",
    params:
        readings=config["readings"],
        model=config["model"],
    log:
        "results/logs/plants.log",
    benchmark:
        "results/benchmarks/plants.tsv"
    script:
        "../scripts/plants.py"
