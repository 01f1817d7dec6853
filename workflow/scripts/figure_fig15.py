"""Thin adapter: rule `figure_fig15`."""
from replication.report.figures import bode_figure, save_figure
from replication.claims.registry import figure
from replication.tables import read_table

bode = read_table(snakemake.input.bode)  # noqa: F821
save_figure(bode_figure(bode, figure("fig15").caption + "\n(this project's mu-synthesis controller, literal plant "
                        "reading, printed W_m)"), snakemake.output.png[:-4])  # noqa: F821
open(snakemake.log[0], "w").write("figure 15\n")  # noqa: F821
