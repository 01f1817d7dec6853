"""Thin adapter: rule `figure_fig10_13`."""
import pandas as pd

from replication.report.figures import ks_figure, mu_figure, save_figure
from replication.report.page import CAPTIONS

curves = pd.read_csv(snakemake.input.curves)  # noqa: F821
out = snakemake.output  # noqa: F821
save_figure(mu_figure(curves, CAPTIONS["fig10"] + "\n(Eq. 44, literal reading)"), out.fig10[:-4])
save_figure(ks_figure(curves, CAPTIONS["fig13"] + "\n(Eq. 44, literal reading)"), out.fig13[:-4])
open(snakemake.log[0], "w").write("figures 10, 13\n")  # noqa: F821
