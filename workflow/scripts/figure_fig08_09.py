"""Thin adapter: rule `figure_fig08_09`."""
from replication.report.figures import rootlocus_figure, save_figure
from replication.claims.registry import figure
from replication.tables import read_table

loci = read_table(snakemake.input.loci)  # noqa: F821
out = snakemake.output  # noqa: F821
save_figure(rootlocus_figure(loci, "eq40", figure("fig08").caption + "\n(Eq. 40, literal plant reading)"), out.fig08[:-4])
save_figure(rootlocus_figure(loci, "eq44", figure("fig09").caption + "\n(Eq. 44, literal plant reading)"), out.fig09[:-4])
open(snakemake.log[0], "w").write("figures 8, 9\n")  # noqa: F821
