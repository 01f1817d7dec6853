"""Thin adapter: rule `figure_time`."""
import numpy as np
from replication.report.figures import ANGLE, TIP, TORQUE, save_figure, time_figure
from replication.claims.registry import entry, figure
from replication.tables import read_table

c = read_table(snakemake.input.curves)  # noqa: F821
out = snakemake.output  # noqa: F821
note = "\n(controller: {}; physical loop reading, literal plant reading; symmetric-log axis)"
f = entry("fig7.perturbed_plant").parameters
uncertain = rf"uncertain plant ($\beta = {f['beta']:g}\bar\beta$, $\eta = {f['eta']:g}\bar\eta$)"
plants = ["nominal plant", uncertain]
# key: columns, legend labels, line styles as the caption prints them, y label, scale, controller
specs = {
    "fig07": (["tip_eq40_perturbed"], [uncertain], ["solid"], TIP, 1.0, "Eq. 40"),
    "fig11": (["theta_nominal", "theta_perturbed"], plants, ["solid", "dashed"], ANGLE, 180 / np.pi, "Eq. 44"),
    "fig12": (["tip_nominal", "tip_perturbed"], plants, ["circles", "solid"], TIP, 1.0, "Eq. 44"),
    "fig14": (["tau_nominal", "tau_perturbed"], plants, ["circles", "solid"], TORQUE, 1.0, "Eq. 44"),
}
for key, (cols, labels, styles, ylabel, scale, controller) in specs.items():
    save_figure(time_figure(c, cols, labels, ylabel, figure(key).caption + note.format(controller), scale, styles),
                out[key][:-4])
open(snakemake.log[0], "w").write("figures 7, 11, 12, 14\n")  # noqa: F821
