"""Thin adapter: rule `figure_fig08_09`."""
import pandas as pd

from replication.report.figures import rootlocus_figure, save_figure
from replication.report.page import CAPTIONS

loci = pd.read_csv(snakemake.input.loci)  # noqa: F821
out = snakemake.output  # noqa: F821
save_figure(rootlocus_figure(loci, "eq40", CAPTIONS["fig08"] + "\n(Eq. 40, literal plant reading)"), out.fig08[:-4])
save_figure(rootlocus_figure(loci, "eq44", CAPTIONS["fig09"] + "\n(Eq. 44, literal plant reading)"), out.fig09[:-4])
open(snakemake.log[0], "w").write("figures 8, 9\n")  # noqa: F821
