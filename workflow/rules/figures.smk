rule figure_fig06:
    """Replicated Fig. 6 and the l_1 envelopes of every damping / error-form reading."""
    input:
        figure="results/uncertainty/figure.csv",
        envelope="results/uncertainty/envelope.csv",
        code=code_inputs("figure_fig06"),
    output:
        png="figures/fig06.png",
        svg="figures/fig06.svg",
        envelope_png="figures/fig06_envelope.png",
        envelope_svg="figures/fig06_envelope.svg",
    params:
        readings=config["readings"],
    log:
        "results/logs/figure_fig06.log",
    benchmark:
        "results/benchmarks/figure_fig06.tsv"
    script:
        "../scripts/figure_fig06.py"


rule figure_fig08_09:
    """Replicated Figs. 8 and 9: root loci of K G* for Eqs. 40 and 44."""
    input:
        loci="results/rootlocus/loci.csv",
        code=code_inputs("figure_fig08_09"),
    output:
        fig08="figures/fig08.png",
        fig08_svg="figures/fig08.svg",
        fig09="figures/fig09.png",
        fig09_svg="figures/fig09.svg",
    log:
        "results/logs/figure_fig08_09.log",
    benchmark:
        "results/benchmarks/figure_fig08_09.tsv"
    script:
        "../scripts/figure_fig08_09.py"


rule figure_fig10_13:
    """Replicated Figs. 10 and 13: mu plots and sigma-bar(K-hat S) for Eq. 44."""
    input:
        curves="results/mu/curves.csv",
        code=code_inputs("figure_fig10_13"),
    output:
        fig10="figures/fig10.png",
        fig10_svg="figures/fig10.svg",
        fig13="figures/fig13.png",
        fig13_svg="figures/fig13.svg",
    log:
        "results/logs/figure_fig10_13.log",
    benchmark:
        "results/benchmarks/figure_fig10_13.tsv"
    script:
        "../scripts/figure_fig10_13.py"


rule figure_time:
    """Replicated Figs. 7, 11, 12 and 14 (physical loop reading)."""
    input:
        curves="results/timeresp/curves.csv",
        code=code_inputs("figure_time"),
    output:
        fig07="figures/fig07.png",
        fig11="figures/fig11.png",
        fig12="figures/fig12.png",
        fig14="figures/fig14.png",
        svg=["figures/fig07.svg", "figures/fig11.svg", "figures/fig12.svg", "figures/fig14.svg"],
    log:
        "results/logs/figure_time.log",
    benchmark:
        "results/benchmarks/figure_time.tsv"
    script:
        "../scripts/figure_time.py"


rule figure_pid:
    """Replicated Figs. 16-18: robust controller against the tuned PID (nominal plant)."""
    input:
        curves="results/pid/curves.csv",
        code=code_inputs("figure_pid"),
    output:
        fig16="figures/fig16.png",
        fig17="figures/fig17.png",
        fig18="figures/fig18.png",
        svg=["figures/fig16.svg", "figures/fig17.svg", "figures/fig18.svg"],
    log:
        "results/logs/figure_pid.log",
    benchmark:
        "results/benchmarks/figure_pid.tsv"
    script:
        "../scripts/figure_pid.py"


rule figure_fig15:
    """Replicated Fig. 15: Bode magnitudes of our full and reduced controllers."""
    input:
        bode="results/synthesis/bode.csv",
        controller="results/synthesis/controller.csv",
        code=code_inputs("figure_fig15"),
    output:
        png="figures/fig15.png",
        svg="figures/fig15.svg",
    log:
        "results/logs/figure_fig15.log",
    benchmark:
        "results/benchmarks/figure_fig15.tsv"
    script:
        "../scripts/figure_fig15.py"
