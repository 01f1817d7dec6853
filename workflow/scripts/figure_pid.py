"""Thin adapter: rule `figure_pid`."""
import numpy as np
import pandas as pd

from replication.report.figures import ANGLE, TIP, TORQUE, save_figure, time_figure
from replication.claims.registry import figure
from replication.tables import read_table

c = read_table(snakemake.input.curves)  # noqa: F821
out = snakemake.output  # noqa: F821
note = "\n(physical loop reading, literal plant reading; symmetric-log axis)"
labels = ["robust (Eq. 44)", "PID"]
# an empty PID column: the pid stage found no stabilising PID within the torque budget (no PID to compare)
missing = {"PID": "no stabilising PID within the torque budget was found"}
specs = {
    "fig16": (["theta_robust", "theta_pid"], ANGLE, 180 / np.pi),
    "fig17": (["tip_robust", "tip_pid"], TIP, 1.0),
    "fig18": (["tau_robust", "tau_pid"], TORQUE, 1.0),
}
for key, (cols, ylabel, scale) in specs.items():
    if c.empty or not set(cols) <= set(c.columns):
        c = pd.DataFrame({"t": [0.0], **{k: [np.nan] for k in cols}})
    save_figure(time_figure(c, cols, labels, ylabel, figure(key).caption + note, scale, ["solid", "dashed"], missing),
                out[key][:-4])
open(snakemake.log[0], "w").write("figures 16-18\n")  # noqa: F821
