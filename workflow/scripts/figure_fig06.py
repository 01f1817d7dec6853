"""Thin adapter: rule `figure_fig06`."""
from replication.settings import stage_settings
from replication.report.figures import envelope_figure, relative_error_figure, save_figure
from replication.claims.readings import UNCERTAINTY_AXES, axis_values, baseline
from replication.claims.registry import figure
from replication.tables import read_table

cfg = stage_settings(snakemake.params)  # noqa: F821
out = snakemake.output  # noqa: F821
curves = read_table(snakemake.input.figure)  # noqa: F821
base = baseline(cfg["readings"])
save_figure(relative_error_figure(curves, figure("fig06").caption + f"\n(plant_parameters={base['plant_parameters']}, "
                                  f"damping={base['damping']:g}, elementwise)"), out.png[:-4])
envelope = read_table(snakemake.input.envelope, dtype={a: str for a in UNCERTAINTY_AXES})  # noqa: F821
plant = {"plant_parameters": base["plant_parameters"]}
if base["plant_parameters"] != "printed":
    plant.update({a: base[a] for a in ("lambdas", "normalisation", "beam_data", "payload_term")})
curves_sel = [{**axis_values({**plant, "damping": z, "relative_error": f}),
               "label": f"damping={z:g}, {f}"}
              for f in cfg["readings"]["relative_error"] for z in cfg["readings"]["damping"]]
save_figure(envelope_figure(envelope, curves_sel, figure("fig06_envelope").caption), out.envelope_png[:-4])
with open(snakemake.log[0], "w") as fh:  # noqa: F821
    fh.write(f"figures: {', '.join(out)}\n")
