"""Thin adapter: rule `figure_fig15`."""
import pandas as pd

from replication.report.figures import bode_figure, save_figure
from replication.report.page import CAPTIONS

bode = pd.read_csv(snakemake.input.bode)  # noqa: F821
save_figure(bode_figure(bode, CAPTIONS["fig15"] + "\n(this project's mu-synthesis controller, literal plant "
                        "reading, printed W_m)"), snakemake.output.png[:-4])  # noqa: F821
open(snakemake.log[0], "w").write("figure 15\n")  # noqa: F821
