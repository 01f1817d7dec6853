"""Stage ``controllers``: orders and stability of the published controllers (Eqs. 40, 44)."""

import numpy as np
import pandas as pd

from ..analysis.controllers import order_analysis
from ..robust.lti import stability_class
from ..tables import quantities_frame, quantity_row
from .chain import published_controllers
from ..settings import settings

def compute(config, registry=None):
    """Tables of the controllers stage: ``quantities`` and ``residues``."""
    config = settings(config)
    Ks = published_controllers(registry)
    tol = {opt: config.controllers[f"rank_tol_{opt}"] for opt in ("exact", "rounded")}
    rows, res = [], []
    for name, K in Ks.items():
        for opt in config.readings.controller_order:
            oa = order_analysis(K, tol[opt])
            ev = "; ".join(f"residue at {p:.4g}: singular values {s[0]:.4g}, {s[1]:.3g} (ratio {s[1] / s[0]:.2g})"
                           for p, s in oa.residue_singular_values.items())
            rows.append(quantity_row(f"{name}_mcmillan_degree", oa.mcmillan_degree, {"controller_order": opt},
                                     evidence=f"common denominator of degree {oa.common_denominator_degree}; {ev}"))
        poles = np.roots(np.atleast_1d(np.squeeze(K.den[0][0])))
        rows.append(quantity_row(f"{name}_stability", stability_class(poles),
                                 evidence="poles " + ", ".join(f"{p.real:.4g}" for p in sorted(poles, key=np.real))))
        for p, s in order_analysis(K).residue_singular_values.items():
            res.append({"controller": name, "pole": p, "sigma_1": s[0], "sigma_2": s[1]})
    return {"quantities": quantities_frame(rows), "residues": pd.DataFrame(res)}
