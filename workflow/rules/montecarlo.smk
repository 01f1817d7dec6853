# Monte Carlo over the box of Eq. 37: scatter into independent chunks, gather a summary.
MC_CHUNKS = list(range(config["montecarlo"]["chunks"]))


rule montecarlo_chunk:
    """One chunk of seeded plants: closed-loop stability and peaks per controller."""
    input:
        parameters="results/plants/parameters.csv",
        coefficients="results/modal/coefficients.csv",
        controller="results/synthesis/controller.csv",
        code=code_inputs("montecarlo_chunk"),
    output:
        chunk="results/montecarlo/chunk_{chunk}.csv",
    params:
        readings=config["readings"],
        model=config["model"],
        weights=config["weights"],
        montecarlo=config["montecarlo"],
    log:
        "results/logs/montecarlo_{chunk}.log",
    benchmark:
        "results/benchmarks/montecarlo_{chunk}.tsv"
    script:
        "../scripts/montecarlo_chunk.py"


rule montecarlo_gather:
    """Fraction stable and the distributions of peak |W_p S| and peak torque."""
    input:
        chunks=expand("results/montecarlo/chunk_{chunk}.csv", chunk=MC_CHUNKS),
        code=code_inputs("montecarlo_gather"),
    output:
        summary="results/montecarlo/summary.csv",
    log:
        "results/logs/montecarlo_gather.log",
    benchmark:
        "results/benchmarks/montecarlo_gather.tsv"
    script:
        "../scripts/montecarlo_gather.py"
