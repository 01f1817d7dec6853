"""Thin adapter: rule `figure_fig15`."""
from replication.report.figures import bode_figure, controller_order, save_figure
from replication.claims.registry import figure, printed
from replication.tables import read_table

bode = read_table(snakemake.input.bode)  # noqa: F821
order = controller_order(read_table(snakemake.input.controller))  # noqa: F821  (the controller bode.csv is of)
save_figure(bode_figure(bode, figure("fig15").caption + "\n(this project's mu-synthesis controller, literal plant "
                        "reading, printed W_m)", order=order, paper_order=printed("dk.order")),
            snakemake.output.png[:-4])  # noqa: F821
open(snakemake.log[0], "w").write("figure 15\n")  # noqa: F821
