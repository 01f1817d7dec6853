
rule controllers:
    """Orders and stability of the published controllers (Eqs. 40, 44)."""
    input:
        code=code_inputs("controllers"),
    output:
        quantities="results/controllers/quantities.csv",
        residues="results/controllers/residues.csv",
    params:
        readings=config["readings"],
        controllers=config["controllers"],
    log:
        "results/logs/controllers.log",
    benchmark:
        "results/benchmarks/controllers.tsv"
    script:
        "../scripts/controllers.py"


rule stability:
    """Closed loops of Eqs. 40 and 44 under every loop and plant reading (Fig. 7, Sec. 4.3 list)."""
    input:
        parameters="results/plants/parameters.csv",
        coefficients="results/modal/coefficients.csv",
        code=code_inputs("stability"),
    output:
        quantities="results/stability/quantities.csv",
        poles="results/stability/poles.csv",
    params:
        readings=config["readings"],
        model=config["model"],
    log:
        "results/logs/stability.log",
    benchmark:
        "results/benchmarks/stability.tsv"
    script:
        "../scripts/stability.py"


rule rootlocus:
    """Root loci of K_ij G*_ij for Eqs. 40 and 44 (Figs. 8, 9)."""
    input:
        parameters="results/plants/parameters.csv",
        code=code_inputs("rootlocus"),
    output:
        quantities="results/rootlocus/quantities.csv",
        unit_gain="results/rootlocus/unit_gain.csv",
        loci="results/rootlocus/loci.csv",
    params:
        readings=config["readings"],
        rootlocus=config["rootlocus"],
    log:
        "results/logs/rootlocus.log",
    benchmark:
        "results/benchmarks/rootlocus.tsv"
    script:
        "../scripts/rootlocus.py"


rule mu:
    """NP, RS, RP, ||W_m T||, ||K S|| of Eq. 44 and the limit of the printed weights (Figs. 10, 13)."""
    input:
        parameters="results/plants/parameters.csv",
        coefficients="results/modal/coefficients.csv",
        controller="results/synthesis/controller.csv",
        code=code_inputs("mu"),
    output:
        quantities="results/mu/quantities.csv",
        curves="results/mu/curves.csv",
        limit="results/mu/limit.csv",
        controllers="results/mu/controllers.csv",
    params:
        readings=config["readings"],
        model=config["model"],
        weights=config["weights"],
        mu_grid=config["mu_grid"],
    log:
        "results/logs/mu.log",
    benchmark:
        "results/benchmarks/mu.tsv"
    priority: 20
    script:
        "../scripts/mu.py"


rule realbox:
    """RS, the margin, RP of Eq. 44 and Fig. 7's claim over the real box of Eq. 37 (robstab)."""
    input:
        parameters="results/plants/parameters.csv",
        coefficients="results/modal/coefficients.csv",
        code=code_inputs("realbox"),
    output:
        quantities="results/realbox/quantities.csv",
        margins="results/realbox/margins.csv",
    params:
        readings=config["readings"],
        model=config["model"],
        realbox=config["realbox"],
    log:
        "results/logs/realbox.log",
    benchmark:
        "results/benchmarks/realbox.tsv"
    priority: 50
    script:
        "../scripts/realbox.py"


rule timeresp:
    """Angle, tip deflection and torque after a 35 degree step (Figs. 7, 11, 12, 14)."""
    input:
        parameters="results/plants/parameters.csv",
        coefficients="results/modal/coefficients.csv",
        code=code_inputs("timeresp"),
    output:
        quantities="results/timeresp/quantities.csv",
        curves="results/timeresp/curves.csv",
    params:
        readings=config["readings"],
        model=config["model"],
        time_response=config["time_response"],
    log:
        "results/logs/timeresp.log",
    benchmark:
        "results/benchmarks/timeresp.tsv"
    script:
        "../scripts/timeresp.py"


rule pid:
    """PID of App. C tuned by minimum ITAE under a torque budget, against Eq. 44 (Figs. 16-18)."""
    input:
        parameters="results/plants/parameters.csv",
        coefficients="results/modal/coefficients.csv",
        code=code_inputs("pid"),
    output:
        quantities="results/pid/quantities.csv",
        gains="results/pid/gains.csv",
        curves="results/pid/curves.csv",
    params:
        readings=config["readings"],
        model=config["model"],
        time_response=config["time_response"],
        pid=config["pid"],
    log:
        "results/logs/pid.log",
    benchmark:
        "results/benchmarks/pid.tsv"
    script:
        "../scripts/pid.py"


rule synthesis:
    """Our own DK-iteration mu-synthesis of the paper's problem, its reductions (Fig. 15)."""
    input:
        parameters="results/plants/parameters.csv",
        code=code_inputs("synthesis"),
    output:
        quantities="results/synthesis/quantities.csv",
        history="results/synthesis/history.csv",
        hsv="results/synthesis/hsv.csv",
        bode="results/synthesis/bode.csv",
        controller="results/synthesis/controller.csv",
    params:
        readings=config["readings"],
        model=config["model"],
        weights=config["weights"],
        synthesis=config["synthesis"],
    log:
        "results/logs/synthesis.log",
    benchmark:
        "results/benchmarks/synthesis.tsv"
    priority: 30
    script:
        "../scripts/synthesis.py"
