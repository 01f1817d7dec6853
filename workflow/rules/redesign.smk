rule redesign:
    """Mu-synthesis on the physically consistent arm, verified on three modes over the real box."""
    input:
        code=code_inputs("redesign"),
    output:
        summary="results/redesign/summary.csv",
        bisection="results/redesign/bisection.csv",
        weights="results/redesign/weights.csv",
        mu="results/redesign/mu.csv",
        responses="results/redesign/responses.csv",
        controller="results/redesign/controller.json",
    params:
        readings=config["readings"],
        model=config["model"],
        redesign=config["redesign"],
        time_response=config["time_response"],
    log:
        "results/logs/redesign.log",
    benchmark:
        "results/benchmarks/redesign.tsv"
    priority: 40
    script:
        "../scripts/redesign.py"


rule figure_redesign:
    """The redesign's mu plot and step responses (not in the paper)."""
    input:
        mu="results/redesign/mu.csv",
        responses="results/redesign/responses.csv",
        code=code_inputs("figure_redesign"),
    output:
        png="figures/fig11_redesign.png",
        svg="figures/fig11_redesign.svg",
    log:
        "results/logs/figure_redesign.log",
    benchmark:
        "results/benchmarks/figure_redesign.tsv"
    script:
        "../scripts/figure_redesign.py"
