rule modal:
    """Beam-data consistency, eigenvalues and modal coefficients (Eqs. 4-17, 31-36)."""
    input:
        code=code_inputs("modal"),
    output:
        quantities="results/modal/quantities.csv",
        coefficients="results/modal/coefficients.csv",
        beam="results/modal/beam.csv",
    params:
        readings=config["readings"],
        model=config["model"],
    log:
        "results/logs/modal.log",
    benchmark:
        "results/benchmarks/modal.tsv"
    script:
        "../scripts/modal.py"
