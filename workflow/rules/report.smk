rule report:
    """The HTML report: scoreboard, claims, figures, readings, provenance."""
    input:
        registry=REGISTRY,
        claims="results/claims.csv",
        verdicts="results/verdicts.csv",
        montecarlo="results/montecarlo/summary.csv",
        history="results/synthesis/history.csv",
        hsv="results/synthesis/hsv.csv",
        unit_gain="results/rootlocus/unit_gain.csv",
        timeresp="results/timeresp/quantities.csv",
        pid_gains="results/pid/gains.csv",
        mu_controllers="results/mu/controllers.csv",
        synthesis="results/synthesis/quantities.csv",
        realbox_margins="results/realbox/margins.csv",
        redesign_summary="results/redesign/summary.csv",
        redesign_bisection="results/redesign/bisection.csv",
        redesign_controller="results/redesign/controller.json",
        figures=["figures/fig06.png", "figures/fig06_envelope.png", "figures/fig07.png", "figures/fig08.png",
                 "figures/fig09.png", "figures/fig10.png", "figures/fig11.png", "figures/fig12.png",
                 "figures/fig13.png", "figures/fig14.png", "figures/fig15.png", "figures/fig16.png", "figures/fig17.png",
                 "figures/fig18.png", "figures/fig11_redesign.png"],
        # the tables the findings summary's causes read (replication/report/causes.py: fact_table_paths)
        facts=[f"results/{s}/quantities.csv" for s in ("modal", "plants", "uncertainty", "controllers", "stability",
                                                       "rootlocus", "mu", "timeresp", "pid", "synthesis", "realbox")]
              + ["results/mu/controllers.csv", "results/plants/poles.csv", "results/plants/parameters.csv"],
        code=code_inputs("report"),
    output:
        html="report/index.html",
    params:
        config=config,
        basedir=workflow.basedir,
    log:
        "results/logs/report.log",
    benchmark:
        "results/benchmarks/report.tsv"
    script:
        "../scripts/report.py"
