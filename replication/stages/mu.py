"""Stage ``mu``: NP, RS, RP (Eqs. 24-28, Fig. 10), ||W_m T||_inf and ||K-hat S||_inf
(Fig. 13) for the modified controller of Eq. 44, and the controller-independent
limit that S + T = I puts on the printed weights."""

import numpy as np
import pandas as pd

from ..analysis.frequency import closed_loop_frequency_data, mu_grid, n_matrix, weight_limit
from ..analysis.loops import closed_loop_poles, loop_plant
from ..claims.readings import axis_values, downstream_plant_readings, is_literal
from ..robust import mussv, stability_class
from ..robust.lti import refined_grid
from ..tables import quantities_frame, quantity_row
from .chain import arm_geometry, nominal, published_controllers, weights
from ..settings import settings

DELTA_BLK = {"full": [[2, 2]], "diagonal": [[1, 1], [1, 1]]}


def _bands(omega, mask):
    out, start = [], None
    for k, m in enumerate(mask):
        if m and start is None:
            start = k
        if start is not None and (not m or k == len(mask) - 1):
            out.append((omega[start], omega[k if m else k - 1]))
            start = None
    return out


def _sig(A):
    return np.linalg.svd(A, compute_uv=False)[:, 0]


def controller_peaks(name, K, Gl, Wm, Wp, Wu, config, r):
    """NP, RS and RP peaks of any controller (rows of the ``controllers`` table), under the first
    N_12 and Delta readings of ``config.readings``."""
    config = settings(config)
    rd = config.readings
    pcl = closed_loop_poles(Gl, K)
    ns = stability_class(pcl)
    row = {**axis_values(r), "controller": name, "closed_loop": ns, "max_real_pole": float(pcl.real.max())}
    if ns != "stable":
        return {**row, "np": np.inf, "rs": np.inf, "rp": np.inf, "wmt": np.inf, "ks": np.inf}
    omega = mu_grid(config, pcl)
    d = closed_loop_frequency_data(Gl, K, Wm, Wp, Wu, omega)
    N = n_matrix(d, rd["n12"][0])
    blk = DELTA_BLK[rd["delta_structure"][0]]
    return {**row, "np": float(_sig(d["wp"] * d["S"]).max()),
            "rs": float(mussv(N[:2, :2], blk, lower=False).upper.max()),
            "rp": float(mussv(N, blk + [[2, 2]], lower=False).upper.max()),
            "wmt": float(_sig(d["wm"] * d["T"]).max()), "ks": float(_sig(d["KS"]).max())}


def compute(config, parameters, coefficients, registry=None, ours=None):
    """Tables of the mu stage: ``quantities``, ``curves`` (literal reading), ``limit`` and
    ``controllers`` (NP, RS, RP of Eq. 40, Eq. 44 and ``ours``, first n12 and Delta readings)."""
    config = settings(config)
    Wm, Wp, Wu = weights(config, registry)
    Kh = published_controllers(registry)["eq44"]
    rd = config.readings
    rows, curves, per_controller = [], [], []
    others = {"eq40": published_controllers(registry)["eq40"], "eq44": Kh}
    if ours is not None:
        others["ours"] = ours
    # controller-independent limit of the printed weights
    g = config.mu_grid
    wl = refined_grid(g["w_min"], g["w_max"], g["limit_points"])
    lim = weight_limit(Wm, Wp, wl)
    bands = _bands(wl, lim > 1)
    band_txt = ", ".join(f"{lo:.3g}-{hi:.3g}" for lo, hi in bands) + " rad/s" if bands else "none"
    k01 = int(np.argmin(np.abs(wl - 0.01)))
    limit_ev = (f"S + T = I gives max(|W_p S|, |W_m T|) >= |W_p||W_m|/(|W_p|+|W_m|) for any controller; "
                f"this exceeds 1 on {band_txt} (it is {lim[k01]:.3g} at 0.01 rad/s)")
    rows.append(quantity_row("np_rs_jointly_possible", not bands, evidence=limit_ev))
    limit_table = pd.DataFrame({"omega": wl, "lower_bound": lim})
    for pr in downstream_plant_readings(rd):
        G = nominal(parameters, pr)
        J, phi = arm_geometry(pr, coefficients, registry)
        for loop in rd["loop"]:
            r = {**pr, "loop": loop}
            Gl = loop_plant(loop, G, J, phi)
            for cname, Kc in others.items():
                per_controller.append(controller_peaks(cname, Kc, Gl, Wm, Wp, Wu, config, r))
            pcl = closed_loop_poles(Gl, Kh)
            ns = stability_class(pcl)
            if ns != "stable":
                ev = f"not nominally stable ({ns}, max Re of the closed loop = {pcl.real.max():.3g}): Eqs. 24-26 fail"
                for q in ("np_peak", "wmt_peak", "ks_peak"):
                    rows.append(quantity_row(q, np.inf, r, evidence=ev))
                rows.append(quantity_row("rs_margin", 0.0, r, evidence=ev))
                for ds in rd["delta_structure"]:
                    rows.append(quantity_row("rs_peak", np.inf, {**r, "delta_structure": ds}, evidence=ev))
                    for n12 in rd["n12"]:
                        rr = {**r, "delta_structure": ds, "n12": n12}
                        rows.append(quantity_row("rp_peak", np.inf, rr, evidence=ev))
                        rows.append(quantity_row("all_achieved", False, rr, evidence=ev))
                continue
            omega = mu_grid(config, pcl)
            d = closed_loop_frequency_data(Gl, Kh, Wm, Wp, Wu, omega)
            npk = _sig(d["wp"] * d["S"])
            wmt = _sig(d["wm"] * d["T"])
            ks = _sig(d["KS"])
            kk = int(np.argmax(npk))
            rows.append(quantity_row("np_peak", npk.max(), r, evidence=(
                f"max sigma-bar(W_p S) at {omega[kk]:.4g} rad/s over {len(omega)} frequencies; {limit_ev}")))
            kk = int(np.argmax(wmt))
            rows.append(quantity_row("wmt_peak", wmt.max(), r, evidence=f"max sigma-bar(W_m T) at {omega[kk]:.4g} rad/s"))
            rows.append(quantity_row("rs_margin", 1.0 / wmt.max(), r, evidence="1 / ||W_m T||_inf"))
            kk = int(np.argmax(ks))
            rows.append(quantity_row("ks_peak", ks.max(), r, evidence=f"max sigma-bar(K-hat S) at {omega[kk]:.4g} rad/s"))
            is_base = is_literal(r, rd)
            for ds in rd["delta_structure"]:
                N = n_matrix(d, rd["n12"][0])
                rs = mussv(N[:2, :2], DELTA_BLK[ds], lower=is_base)
                kk = int(np.argmax(rs.upper))
                rows.append(quantity_row("rs_peak", rs.upper.max(), {**r, "delta_structure": ds}, evidence=(
                    f"mu upper bound of N_11 = W_m T_1 ({ds} Delta) peaks at {omega[kk]:.4g} rad/s")))
                for n12 in rd["n12"]:
                    N = n_matrix(d, n12)
                    blk = DELTA_BLK[ds] + [[2, 2]]
                    rp = mussv(N, blk, lower=is_base)
                    kk = int(np.argmax(rp.upper))
                    rr = {**r, "delta_structure": ds, "n12": n12}
                    rows.append(quantity_row("rp_peak", rp.upper.max(), rr, evidence=(
                        f"mu upper bound of N ({ds} Delta, N_12 {n12}) peaks at {omega[kk]:.4g} rad/s, "
                        f"lower bound there {rp.lower[kk] if is_base else float('nan'):.4g}")))
                    ok = bool(npk.max() < 1 and rs.upper.max() < 1 and rp.upper.max() < 1)
                    rows.append(quantity_row("all_achieved", ok, rr, evidence=(
                        f"NP {npk.max():.3g}, RS {rs.upper.max():.3g}, RP {rp.upper.max():.3g} (all must be < 1); "
                        f"{limit_ev}")))
                    if is_base and ds == rd["delta_structure"][0] and n12 == rd["n12"][0]:
                        curves.append(pd.DataFrame({"omega": omega, "np": npk, "rs_upper": rs.upper,
                                                    "rs_lower": rs.lower, "rp_upper": rp.upper,
                                                    "rp_lower": rp.lower, "ks": ks, "wmt": wmt,
                                                    "limit": weight_limit(Wm, Wp, omega)}))
    curves = pd.concat(curves, ignore_index=True) if curves else pd.DataFrame(
        columns=["omega", "np", "rs_upper", "rs_lower", "rp_upper", "rp_lower", "ks", "wmt", "limit"])
    return {"quantities": quantities_frame(rows), "curves": curves, "limit": limit_table,
            "controllers": pd.DataFrame(per_controller)}
