"""Stage ``mu``: NP, RS, RP (Eqs. 24-28, Fig. 10), ||W_m T||_inf and ||K-hat S||_inf
(Fig. 13) for the modified controller of Eq. 44, and the controller-independent
limit that S + T = I puts on the printed weights."""

import control
import numpy as np
import pandas as pd

from ..analysis.frequency import (closed_loop_frequency_data, mu_grid, n_matrix, n_system, subsystem,
                                  weight_limit, weighted_sensitivities)
from ..analysis.loops import closed_loop_poles
from ..claims.compare import UNSTABLE, unstable_evidence
from ..claims.readings import axis_values, is_literal
from ..robust import hinfnorm, mussv, stability_class
from ..robust.peak import mu_peak
from ..robust.lti import refined_grid
from ..tables import quantities_frame, quantity_row
from .chain import loop_cases, published_controllers, weights
from ..settings import settings

DELTA_BLK = {"full": [[2, 2]], "diagonal": [[1, 1], [1, 1]]}

#: Relative accuracy of an AB13DD norm as this stage uses it (its tolerance is 1e-10 on the gain, but next to
#: nearly undamped poles its gain was measured up to 2e-5 off: replication.robust.hinf._closed_loop_norm).
NORM_ACCURACY = 2e-5
#: Relative accuracy of a refined mu peak (replication.robust.peak.mu_peak: the peak frequency located to
#: 1e-6 relative; the upper bound at it is certified by its scalings, whose iterations stop at 1e-7 to 1e-10
#: relative in replication.robust.mu_upper: 1e-5 is a conservative statement of both).
PEAK_ACCURACY = 1e-5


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


def _where(f):
    return "omega = 0" if f == 0 else ("omega -> infinity" if not np.isfinite(f) else f"omega = {f:.7g} rad/s")


def norm_evidence(value, freq, what):
    """Evidence of an exact H-infinity norm: ``"||W_p S||_inf = X at omega = Y rad/s (AB13DD)"``."""
    return f"{what} = {value:.6g} at {_where(freq)} (AB13DD)"


def exact_norms(Gl, K, Wm, Wp):
    """||W_p S||_inf, ||W_m T||_inf and ||K S||_inf of one stable loop by AB13DD.

    Returns
    -------
    dict
        ``np``, ``wmt``, ``ks``: (value, peak frequency [rad/s]).
    """
    ws = weighted_sensitivities(Gl, K, Wm, Wp)
    return {k: hinfnorm(ws[src]) for k, src in (("np", "WpS"), ("wmt", "WmT"), ("ks", "KS"))}


def exact_peaks(Gl, K, Wm, Wp, Wu, omega, blk, n12_options, lower=True, norms=None):
    """Exact NP, ||W_m T||, ||K S|| (AB13DD, :func:`exact_norms`, or ``norms`` already computed) and
    refined RS, RP mu peaks of one stable loop.

    Returns
    -------
    dict
        ``np``, ``wmt``, ``ks``: (value, frequency); ``rs``: :class:`replication.robust.peak.MuPeak`;
        ``rp``: {n12: MuPeak}.
    """
    n = Gl.noutputs
    out = dict(exact_norms(Gl, K, Wm, Wp) if norms is None else norms)
    systems = {n12: n_system(Gl, K, Wm, Wp, Wu, n12) for n12 in n12_options}
    N0 = systems[n12_options[0]]
    out["rs"] = mu_peak(subsystem(N0, range(n), range(n)), blk, omega=omega, lower=lower)
    out["rp"] = {n12: mu_peak(N, blk + [[n, n]], omega=omega, frequencies=[out["np"][1], out["rs"].frequency],
                              lower=lower)
                 for n12, N in systems.items()}
    return out


def margin_row(rs, reading, ds, wmv, wmf):
    """The stability margin of Sec. 4.3 under the cover: 1 / mu_Delta(N_11), N_11 = W_m T_1 of Eq. 28 (the RS
    quantity of Eq. 25, the same computation as ``rs_peak``), as the interval [1 / upper, 1 / lower] of the
    refined mu peak (one point for a full Delta, where mu is sigma-bar). One definition for every reading:
    under ``uncertainty_model: real_box`` it is robstab's margin of the same loop (stage ``realbox``)."""
    lo_mu = rs.lower if np.isfinite(rs.lower) and rs.lower > 0 else np.nan
    hi = 1.0 / lo_mu if np.isfinite(lo_mu) else np.inf        # no lower bound: the margin is at least 1/upper
    point = np.isfinite(lo_mu) and rs.lower >= rs.upper * (1 - PEAK_ACCURACY)      # mu known to the accuracy
    return quantity_row("rs_margin", 1.0 / rs.upper, reading, evidence=(
        f"1 / mu_Delta(N_11) with N_11 = W_m T_1 (Eqs. 25, 28; {ds} Delta): "
        + rs.describe("mu upper bound") + f"; for comparison, the output-side ||W_m T||_inf of Sec. 3's "
        f"stacked N is {wmv:.6g} at {_where(wmf)}, 1 / it = {1 / wmv:.4g}"), accuracy=PEAK_ACCURACY,
        bracket=None if point else (1.0 / rs.upper, max(hi, 1.0 / rs.upper)))


def controller_peaks(name, K, Gl, Wm, Wp, Wu, config, r):
    """NP, RS and RP peaks (exact: AB13DD and refined mu peaks) of any controller (rows of the
    ``controllers`` table), under the first N_12 and Delta readings of ``config.readings``."""
    config = settings(config)
    rd = config.readings
    pcl = closed_loop_poles(Gl, K)
    ns = stability_class(pcl)
    row = {**axis_values(r), "controller": name, "closed_loop": ns, "max_real_pole": float(pcl.real.max())}
    if ns != "stable":
        return {**row, "np": np.inf, "rs": np.inf, "rp": np.inf, "wmt": np.inf, "ks": np.inf}
    pk = exact_peaks(Gl, K, Wm, Wp, Wu, mu_grid(config, pcl), DELTA_BLK[rd["delta_structure"][0]],
                     [rd["n12"][0]], lower=False)
    return {**row, "np": pk["np"][0], "rs": pk["rs"].upper, "rp": pk["rp"][rd["n12"][0]].upper,
            "wmt": pk["wmt"][0], "ks": pk["ks"][0]}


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
    lim0 = float(weight_limit(Wm, Wp, np.array([0.0]))[0])          # the bound at omega = 0, below the grid
    if lim0 > 1 and bands and bands[0][0] == wl[0]:
        bands[0] = (0.0, bands[0][1])
    elif lim0 > 1:
        bands.insert(0, (0.0, 0.0))
    band_txt = ", ".join(f"{lo:.3g}-{hi:.3g}" for lo, hi in bands) + " rad/s" if bands else "none"
    k01 = int(np.argmin(np.abs(wl - 0.01)))
    limit_ev = (f"S + T = I gives max(|W_p S|, |W_m T|) >= |W_p||W_m|/(|W_p|+|W_m|) for any controller; "
                f"this exceeds 1 on {band_txt} (it is {lim0:.3g} at omega = 0 and {lim[k01]:.3g} at 0.01 rad/s)")
    rows.append(quantity_row("np_rs_jointly_possible", not bands, evidence=limit_ev))
    rows.append(quantity_row("wm_at_0", float(np.abs(control.evalfr(Wm, 0))), evidence="|W_m(0)| of Eq. 38"))
    rows.append(quantity_row("wp_at_0", float(np.abs(control.evalfr(Wp, 0))), evidence="|W_p(0)| of Eq. 39"))
    rows.append(quantity_row("weight_limit_at_0", lim0, evidence=(
        "|W_p(0)| |W_m(0)| / (|W_p(0)| + |W_m(0)|): the least max(|W_p S|, |W_m T|) any controller can have at "
        "omega = 0 (S + T = I)")))
    limit_table = pd.DataFrame({"omega": wl, "lower_bound": lim})
    cover = "cover" in rd["uncertainty_model"]
    for case in loop_cases(config, parameters, coefficients, registry):
        r, Gl = case.reading, case.plant
        rc = {**r, "uncertainty_model": "cover"}     # RS, RP, the margin: the disc of W_m (real_box: stage realbox)
        for cname, Kc in others.items():
            per_controller.append(controller_peaks(cname, Kc, Gl, Wm, Wp, Wu, config, r))
        pcl = closed_loop_poles(Gl, Kh)
        ns = stability_class(pcl)
        if ns != "stable":
            ev = unstable_evidence(pcl.real.max(), "closed loop with Eq. 44; not nominally stable: Eqs. 24-26 fail", ns)
            for q in ("np_peak", "wmt_peak", "ks_peak"):
                rows.append(quantity_row(q, UNSTABLE, r, evidence=ev))
            if not cover:
                continue
            for ds in rd["delta_structure"]:
                rows.append(quantity_row("rs_margin", UNSTABLE, {**rc, "delta_structure": ds}, evidence=ev))
                rows.append(quantity_row("rs_peak", UNSTABLE, {**rc, "delta_structure": ds}, evidence=ev))
                for n12 in rd["n12"]:
                    rr = {**rc, "delta_structure": ds, "n12": n12}
                    rows.append(quantity_row("rp_peak", UNSTABLE, rr, evidence=ev))
                    rows.append(quantity_row("all_achieved", UNSTABLE, rr, evidence=ev))
            continue
        omega = mu_grid(config, pcl)
        is_base = is_literal(r, rd)
        d = closed_loop_frequency_data(Gl, Kh, Wm, Wp, Wu, omega)
        norms = exact_norms(Gl, Kh, Wm, Wp)
        (npv, npf), (wmv, wmf), (ksv, ksf) = (norms[k] for k in ("np", "wmt", "ks"))
        rows.append(quantity_row("np_peak", npv, r, evidence=(
            f"{norm_evidence(npv, npf, '||W_p S||_inf')}; {limit_ev}"), accuracy=NORM_ACCURACY))
        rows.append(quantity_row("wmt_peak", wmv, r, evidence=norm_evidence(wmv, wmf, "||W_m T||_inf"),
                                 accuracy=NORM_ACCURACY))
        rows.append(quantity_row("ks_peak", ksv, r, evidence=norm_evidence(ksv, ksf, "||K-hat S||_inf"),
                                 accuracy=NORM_ACCURACY))
        cover_rows = rows if cover else []       # the curves are computed either way
        for ds in rd["delta_structure"]:
            pk = exact_peaks(Gl, Kh, Wm, Wp, Wu, omega, DELTA_BLK[ds], list(rd["n12"]), norms=norms)
            rs = pk["rs"]
            cover_rows.append(quantity_row("rs_peak", rs.upper, {**rc, "delta_structure": ds}, evidence=(
                rs.describe(f"mu of N_11 = W_m T_1 ({ds} Delta): upper bound")), accuracy=PEAK_ACCURACY))
            cover_rows.append(margin_row(rs, {**rc, "delta_structure": ds}, ds, wmv, wmf))
            for n12 in rd["n12"]:
                rp = pk["rp"][n12]
                rr = {**rc, "delta_structure": ds, "n12": n12}
                cover_rows.append(quantity_row("rp_peak", rp.upper, rr, evidence=(
                    rp.describe(f"mu of N ({ds} Delta, N_12 {n12}): upper bound")), accuracy=PEAK_ACCURACY))
                ok = bool(npv < 1 and rs.upper < 1 and rp.upper < 1)
                cover_rows.append(quantity_row("all_achieved", ok, rr, evidence=(
                    f"NP {npv:.3g}, RS {rs.upper:.3g}, RP {rp.upper:.3g} (all must be < 1; exact peaks); "
                    f"{limit_ev}"), margin=min(abs(v - 1) / v for v in (npv, rs.upper, rp.upper)),
                    accuracy=max(NORM_ACCURACY, PEAK_ACCURACY)))
                if is_base and ds == rd["delta_structure"][0] and n12 == rd["n12"][0]:
                    N = n_matrix(d, n12)
                    rsg = mussv(N[:2, :2], DELTA_BLK[ds], lower=True)
                    rpg = mussv(N, DELTA_BLK[ds] + [[2, 2]], lower=True)
                    curves.append(pd.DataFrame({"omega": omega, "np": _sig(d["wp"] * d["S"]),
                                                "rs_upper": rsg.upper, "rs_lower": rsg.lower,
                                                "rp_upper": rpg.upper, "rp_lower": rpg.lower,
                                                "ks": _sig(d["KS"]), "wmt": _sig(d["wm"] * d["T"]),
                                                "limit": weight_limit(Wm, Wp, omega)}))
    curves = pd.concat(curves, ignore_index=True) if curves else pd.DataFrame(
        columns=["omega", "np", "rs_upper", "rs_lower", "rp_upper", "rp_lower", "ks", "wmt", "limit"])
    return {"quantities": quantities_frame(rows), "curves": curves, "limit": limit_table,
            "controllers": pd.DataFrame(per_controller)}
