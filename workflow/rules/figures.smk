rule figure_fig06:
    """Replicated Fig. 6 and the l_1 envelopes of every damping / error-form reading."""
    input:
        figure="results/uncertainty/figure.csv",
        envelope="results/uncertainty/envelope.csv",
        code=pkg("figures.py", "readings.py"),
    output:
        png="figures/fig06.png",
        svg="figures/fig06.svg",
        envelope_png="figures/fig06_envelope.png",
        envelope_svg="figures/fig06_envelope.svg",
    params:
        readings=config["readings"],
    log:
        "results/logs/figure_fig06.log",
    script:
        "../scripts/figure_fig06.py"
