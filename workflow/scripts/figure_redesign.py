"""Thin adapter: rule `figure_redesign`."""
from replication.claims.registry import figure
from replication.report.figures import redesign_figure, save_figure
from replication.tables import read_table

inp, out = snakemake.input, snakemake.output  # noqa: F821
save_figure(redesign_figure(read_table(inp.mu), read_table(inp.responses), figure("fig11_redesign").caption),
            out.png[:-4])
open(snakemake.log[0], "w").write("figure redesign\n")  # noqa: F821
