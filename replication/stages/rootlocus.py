"""Stage ``rootlocus``: root loci of K_ij G*_ij (Eqs. 42-43) for Eqs. 40 and 44 (Figs. 8-9)."""

import numpy as np
import pandas as pd

from ..analysis.controllers import g_star, siso_entry
from ..robust.lti import stability_class
from ..claims.readings import axis_values, downstream_plant_readings, is_literal
from ..analysis.rootlocus import root_locus
from ..tables import quantities_frame, quantity_row
from .chain import nominal, published_controllers
from ..settings import settings

PAIRS = ((1, 1), (2, 2), (2, 1), (1, 2))


def _loci(K, G, gains):
    gs = g_star(G)
    out = {}
    for ij in PAIRS:
        L = siso_entry(K, *ij) * gs[ij]
        out[ij] = root_locus(np.squeeze(L.num[0][0]), np.squeeze(L.den[0][0]), gains)
    return out


def _match(a, b):
    """Largest distance from a pole of ``a`` to the nearest of ``b``, relative to max |a|."""
    a, b = np.asarray(a), np.asarray(b)
    if a.size != b.size:
        return np.inf
    d = max(np.min(np.abs(b - p)) for p in a)
    return d / max(np.max(np.abs(a)), 1e-300)


def compute(config, parameters, registry=None):
    """Tables of the rootlocus stage: ``quantities``, ``unit_gain`` and ``loci`` (literal reading)."""
    config = settings(config)
    rc = config.rootlocus
    gains = np.logspace(np.log10(rc["k_min"]), np.log10(rc["k_max"]), rc["n_gains"])
    similar_rtol = rc["similar_rtol"]
    Ks = published_controllers(registry)
    rows, unit, loci_rows = [], [], []
    for pr in downstream_plant_readings(config.readings):
        G = nominal(parameters, pr)
        for cname, K in Ks.items():
            loci = _loci(K, G, gains)
            for ij, rl in loci.items():
                unit.append({**axis_values(pr), "controller": cname, "pair": f"{ij[0]}{ij[1]}",
                             "max_real": rl.max_real_unit_gain, "class": stability_class(rl.unit_gain_poles)})
            diag = [stability_class(loci[ij].unit_gain_poles) for ij in ((1, 1), (2, 2))]
            cls = "unstable" if "unstable" in diag else ("marginal" if "marginal" in diag else "stable")
            ev = "; ".join(f"K{ij[0]}{ij[1]}G*{ij[0]}{ij[1]}: max Re at unit gain {loci[ij].max_real_unit_gain:.3g}"
                           for ij in PAIRS)
            rows.append(quantity_row(f"{cname}_rootlocus_stability", cls, pr, evidence=ev))
            if cname == "eq40":
                sim = []
                for off, dia in (((2, 1), (1, 1)), ((1, 2), (2, 2))):
                    same = (stability_class(loci[off].unit_gain_poles) == stability_class(loci[dia].unit_gain_poles))
                    dist = _match(loci[dia].unit_gain_poles, loci[off].unit_gain_poles)
                    sim.append((same and dist <= similar_rtol, off, dia, dist, same))
                ok = all(s[0] for s in sim)
                ev2 = "; ".join(f"K{o[0]}{o[1]}G*{o[0]}{o[1]} vs K{d[0]}{d[1]}G*{d[0]}{d[1]}: same class {same}, "
                                f"unit-gain poles within {dist:.2g} (relative; similar if <= {similar_rtol:g})"
                                for _, o, d, dist, same in sim)
                rows.append(quantity_row("eq40_offdiagonal_loci_similar", ok, pr, evidence=ev2))
            is_base = is_literal(pr, config.readings)
            if is_base:
                for ij, rl in loci.items():
                    for g, ps in zip(rl.gains, rl.poles):
                        for k, q in enumerate(ps):
                            loci_rows.append({"controller": cname, "pair": f"{ij[0]}{ij[1]}", "gain": g,
                                              "branch": k, "real": q.real, "imag": q.imag})
    return {"quantities": quantities_frame(rows), "unit_gain": pd.DataFrame(unit),
            "loci": pd.DataFrame(loci_rows)}
