"""Stage ``stability``: closed loops of the published controllers under every loop,
arm-model and plant reading: Fig. 7 (Eq. 40 on the perturbed plant) and the nominal-stability
list of Sec. 4.3 for K-hat (Eq. 44)."""

import control
import numpy as np
import pandas as pd

from ..analysis.loops import closed_loop_maps, closed_loop_poles
from ..claims.compare import UNDEFINED
from ..robust.lti import stability_class
from ..claims.readings import axis_values
from ..tables import quantities_frame, quantity_row
from .chain import NO_PERTURBATION, loop_cases, published_controllers
from ..settings import settings


def _ev(p):
    p = np.asarray(p)
    near = p[p.real > -1e-3 * np.maximum(1, np.abs(p))]
    txt = f"max Re = {p.real.max():.3g}"
    if near.size:
        txt += "; poles with Re > -1e-3 |p|: " + ", ".join(f"{q.real:.3g}{q.imag:+.4g}j" for q in
                                                         sorted(near, key=lambda q: -q.real)[:6])
    return txt


def compute(config, parameters, coefficients, registry=None):
    """Tables of the stability stage: ``quantities`` and ``poles``."""
    config = settings(config)
    Ks = published_controllers(registry)
    Kh = Ks["eq44"]
    rows, pole_rows = [], []
    pk = np.linalg.eigvals(control.ss(Kh).A)
    rows.append(quantity_row("K_hat_stability", stability_class(pk), evidence=_ev(pk)))
    cover = "cover" in config.readings["uncertainty_model"]
    for case in loop_cases(config, parameters, coefficients, registry):
        r, Gl = case.reading, case.plant
        rc = {**r, "uncertainty_model": "cover"}      # Fig. 7's point perturbation (real_box: stage realbox)
        for cname, K in Ks.items():
            for pname, P in (("nominal", Gl), ("perturbed", case.perturbed)):
                if P is None:
                    if cname == "eq40":
                        if cover:
                            rows.append(quantity_row("eq40_perturbed_stability", UNDEFINED, rc,
                                                     evidence=NO_PERTURBATION))
                    continue
                p = closed_loop_poles(P, K)
                for q in p:
                    pole_rows.append({**axis_values(r), "controller": cname, "plant": pname,
                                      "real": q.real, "imag": q.imag})
                if cname == "eq40" and pname == "perturbed" and cover:
                    rows.append(quantity_row("eq40_perturbed_stability", stability_class(p), rc, evidence=_ev(p)))
                if cname == "eq40" and pname == "nominal":
                    rows.append(quantity_row("eq40_nominal_stability", stability_class(p), r, evidence=_ev(p)))
        maps = closed_loop_maps(Gl, Kh)
        pcl = closed_loop_poles(Gl, Kh)
        shared = "closed-loop poles of the interconnection (shared by S, T, SG, K-hat S): " + _ev(pcl)
        for q in ("S", "SG", "T"):
            rows.append(quantity_row(f"{q}_stability", stability_class(pcl), r, evidence=shared))
        rows.append(quantity_row("K_hat_S_stability", stability_class(pcl), r, evidence=shared))
        pkg = np.linalg.eigvals(maps["KG"].A)
        rows.append(quantity_row("K_hat_G_stability", stability_class(pkg), r,
                                 evidence="poles of K-hat and of the plant: " + _ev(pkg)))
    return {"quantities": quantities_frame(rows), "poles": pd.DataFrame(pole_rows)}
