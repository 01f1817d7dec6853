"""Thin adapter: rule `figure_time`."""
import numpy as np
from replication.report.figures import save_figure, time_figure
from replication.claims.registry import figure
from replication.tables import read_table

c = read_table(snakemake.input.curves)  # noqa: F821
out = snakemake.output  # noqa: F821
note = "\n(physical loop reading, literal plant reading; symmetric-log axis)"
specs = {
    "fig07": (["tip_eq40_perturbed"], ["Eq. 40, perturbed plant"], "y(l) [m]", 1.0),
    "fig11": (["theta_nominal", "theta_perturbed"], ["nominal", "perturbed"], "theta [deg]", 180 / np.pi),
    "fig12": (["tip_nominal", "tip_perturbed"], ["nominal", "perturbed"], "y(l) [m]", 1.0),
    "fig14": (["tau_nominal", "tau_perturbed"], ["nominal", "perturbed"], "tau [N m]", 1.0),
}
for key, (cols, labels, ylabel, scale) in specs.items():
    save_figure(time_figure(c, cols, labels, ylabel, figure(key).caption + note, scale), out[key][:-4])
open(snakemake.log[0], "w").write("figures 7, 11, 12, 14\n")  # noqa: F821
