"""Thin adapter: rule `figure_fig10_13`."""
from replication.report.figures import ks_figure, mu_figure, save_figure
from replication.claims.registry import figure
from replication.tables import read_table

curves = read_table(snakemake.input.curves)  # noqa: F821
out = snakemake.output  # noqa: F821
save_figure(mu_figure(curves, figure("fig10").caption + "\n(Eq. 44, literal reading)"), out.fig10[:-4])
save_figure(ks_figure(curves, figure("fig13").caption + "\n(Eq. 44, literal reading)"), out.fig13[:-4])
open(snakemake.log[0], "w").write("figures 10, 13\n")  # noqa: F821
