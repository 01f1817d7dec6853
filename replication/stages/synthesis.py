"""Stage ``synthesis``: our own mu-synthesis of the paper's problem (Sec. 4.3, Figs. 3-4,
Eq. 28), its reductions to 2nd and 3rd order (Fig. 15), and the comparison with Eq. 40.

The generalised plant is :func:`replication.interconnection.generalized_plant` with
W_m (printed, or fitted by ``ucover``) and W_p of Eq. 39. The undamped plant needs
no shift: its imaginary-axis modes are controllable from u and observable from y,
and no invariant zero lies on the axis (``hinfsyn`` checks and would say so).
"""

import control
import numpy as np
import pandas as pd

from ..analysis.interconnection import generalized_plant
from ..model.plant import corner_plants, plant_ss, poles
from ..claims.readings import axis_values, downstream_plant_readings, is_literal, label
from ..robust import freqresp as ss_freqresp
from ..claims.compare import UNDEFINED
from ..robust import HinfError, musyn, reduce, ucover
from ..robust.lti import linfnorm
from ..robust.lti import refined_grid, relative_cluster
from ..tables import quantities_frame, quantity_row, state_space_table
from ..model.uncertainty import frequency_grid
from . import paper
from .chain import nominal, published_controllers, weights
from ..settings import settings

REDUCED_ORDERS = (2, 3)


def dk_grid(G, sy):
    """Log grid over [w_min, w_max] of config ``synthesis`` plus ``n_dense`` points within
    +-``spread`` of each pole magnitude of G."""
    return refined_grid(sy["w_min"], sy["w_max"], sy["n_points"],
                        [relative_cluster(p, 1 - sy["spread"], 1 + sy["spread"], sy["n_dense"])
                         for p in np.abs(poles(G)) if p > 0])


def fitted_weight(G, box, sy, order=2):
    """ucover's order-2 input-multiplicative weight for the 64 corner plants of G, on the
    ``ucover_*`` grid of config ``synthesis`` (``sy``)."""
    corners = corner_plants(G, box)
    omega = frequency_grid([G] + corners, sy["ucover_w_min"], sy["ucover_w_max"], sy["ucover_points"],
                           sy["ucover_dense"])
    r = ucover([plant_ss(c) for c in corners], plant_ss(G), order, omega=omega)
    return r


def perturbed(P, size):
    """P with each entry a_ij of its A matrix times 1 + size (-1)^(i + j): a deterministic perturbation of the data
    far above rounding (size 1e-10 against 1e-16) and far below anything physical, to test whether a result is
    determined by the data (:func:`dk_undetermined`)."""
    A = np.asarray(P.A, dtype=float)
    sign = (-1.0) ** np.add.outer(np.arange(A.shape[0]), np.arange(A.shape[1]))
    return control.ss(A * (1 + size * sign), P.B, P.C, P.D)


def dk_undetermined(res, probe, size):
    """Why the DK-iteration's controller is not a result ("" when it is): it did not converge, or the same
    iteration on the plant perturbed by ``size`` (:func:`perturbed`; ``probe`` its MusynResult, or the
    exception it raised, or None without a probe) ends differently: not converged, another kept iterate or
    order, or a peak mu more than TolPerf away."""
    if not res.converged:
        return "the DK-iteration did not converge"
    if probe is None:
        return ""
    if isinstance(probe, Exception):
        return f"the DK-iteration on the plant perturbed by {size:g} relative fails ({probe})"
    if not probe.converged:
        return f"the DK-iteration on the plant perturbed by {size:g} relative does not converge"
    if (probe.best_iteration, probe.K.nstates) != (res.best_iteration, res.K.nstates):
        return (f"the DK-iteration on the plant perturbed by {size:g} relative keeps iteration "
                f"{probe.best_iteration} (order {probe.K.nstates}) instead of {res.best_iteration} "
                f"(order {res.K.nstates})")
    if abs(probe.peak_mu - res.peak_mu) > res.tol_perf * res.peak_mu:
        return (f"the DK-iteration on the plant perturbed by {size:g} relative ends at peak mu "
                f"{probe.peak_mu:.4g} instead of {res.peak_mu:.4g}, more than TolPerf {res.tol_perf:g} apart")
    return ""


def probe_summary(probe, size):
    """Evidence: how the DK-iteration on the perturbed plant ended."""
    if isinstance(probe, Exception):
        return f"on the plant perturbed by {size:g} relative: no controller ({probe})"
    hist = " -> ".join(f"{m:.4g}" for m in probe.history["peak_mu"])
    return (f"on the plant perturbed by {size:g} relative: {'converged' if probe.converged else 'not converged'}, "
            f"kept iteration {probe.best_iteration} (order {probe.K.nstates}), peak mu {probe.peak_mu:.4g}; "
            f"by iteration: {hist}")


def dk_summary(res):
    """One sentence on a :class:`replication.robust.dk.MusynResult`: how the iteration ended (converged by
    ``tol_perf``, the iteration limit, a failed K-step), the kept iterate and the peak mu history."""
    hist = " -> ".join(f"{m:.4g}" for m in res.history["peak_mu"])
    if res.converged:
        how = (f"converged: no iteration after iteration {res.best_iteration} lowered the peak mu by more than "
               f"{100 * res.tol_perf:g} %")
    elif res.stopped:
        how = f"not converged: stopped at {res.stopped}"
    else:
        how = f"not converged: the iteration limit ({len(res.history)} iterations) was reached while still improving"
    return (f"DK-iteration {how}; kept iteration {res.best_iteration} (order {res.K.nstates}): peak mu "
            f"{res.peak_mu:.4g} at {res.peak_omega:.4g} rad/s (refined peak search); peak mu by iteration: {hist}; "
            f"the printed weights force mu >= |W_p||W_m|/(|W_p|+|W_m|) at low frequency for any controller")


def relative_hinf_error(K, Kr):
    """||K - K_r||_inf / ||K||_inf by AB13DD, as L-infinity norms (sup over omega of sigma-bar), which are
    the H-infinity norms for a stable K and stay defined for a DK controller with unstable poles (the
    reduction keeps its unstable part)."""
    return linfnorm(control.ss(K) - control.ss(Kr))[0] / linfnorm(K)[0]


def compute(config, parameters, registry=None):
    """Tables of the synthesis stage: ``quantities``, ``history``, ``hsv`` and ``bode``."""
    config = settings(config)
    rd = config.readings
    sy = config.synthesis
    Wm_printed, Wp, _ = weights(config, registry)
    K40 = published_controllers(registry)["eq40"]
    box = paper.uncertainty_box(config, registry)
    rows, hist, hsv_rows, bode = [], [], [], []
    controller = pd.DataFrame(columns=["matrix", "row", "col", "value"])
    for pr in downstream_plant_readings(rd):
        G = nominal(parameters, pr)
        for wopt in rd["uncertainty_weight"]:
            r = {**pr, "uncertainty_weight": wopt}
            if wopt == "printed":
                Wm, wev = Wm_printed, "W_m of Eq. 38"
            else:
                uc = fitted_weight(G, box, sy)
                Wm = uc.W
                wd = refined_grid(sy["ucover_w_min"], sy["ucover_w_max"], sy["compare_points"])
                ratio = np.abs(ss_freqresp(Wm, wd)[0, 0]) / np.abs(ss_freqresp(Wm_printed, wd)[0, 0])
                wev = (f"ucover weight (uncovered: {uc.uncovered.size} grid points with unbounded relative error); "
                       f"|W_fit| / |W_m of Eq. 38| ranges {ratio.min():.3g}..{ratio.max():.3g}")
                rows.append(quantity_row("ucover_over_eq38_max", float(ratio.max()), r, evidence=wev))
            P = generalized_plant(plant_ss(G), Wm, Wp)
            omega = dk_grid(G, sy)
            print(f"musyn: {label(r)}", flush=True)
            try:
                res = musyn(P, 2, 2, [[2, 2], [2, 2]], omega, max_iter=sy["max_iter"], verbose=True)
                probe = None
                if sy["probe"] > 0 and res.converged:     # a run that did not converge is undetermined already
                    print(f"musyn (probe: A perturbed by {sy['probe']:g} relative): {label(r)}", flush=True)
                    try:
                        probe = musyn(perturbed(P, sy["probe"]), 2, 2, [[2, 2], [2, 2]], omega,
                                      max_iter=sy["max_iter"], verbose=True)
                    except (HinfError, RuntimeError) as exc:
                        probe = exc
            except (HinfError, RuntimeError) as exc:
                ev = f"{wev}; no controller: {exc}"
                for q in ("k_order", "synthesis_peak_mu", "reduction_accurate", "reduced_vs_eq40"):
                    rows.append(quantity_row(q, UNDEFINED, r, evidence=ev))
                continue
            for _, h in res.history.iterrows():
                hist.append({**axis_values(r), **h.to_dict()})
            K = res.K
            why = dk_undetermined(res, probe, sy["probe"])
            ev = f"{wev}; {dk_summary(res)}" + (f"; {probe_summary(probe, sy['probe'])}" if probe is not None else "")
            undecided = bool(why)
            rows.append(quantity_row("k_order", UNDEFINED if undecided else K.nstates, r, evidence=(
                f"not determined: {why}, so the order of its kept iterate ({K.nstates}) is that of an arbitrary "
                f"iterate; {ev}" if undecided else ev)))
            rows.append(quantity_row("synthesis_peak_mu", res.peak_mu, r, evidence=ev))
            errs = {}
            for order in REDUCED_ORDERS:
                red = reduce(K, order)
                errs[order] = relative_hinf_error(K, red.sys)
                for k, h in enumerate(red.hsv):
                    hsv_rows.append({**axis_values(r), "order": order, "index": k + 1, "hsv": h})
                if order == 2:
                    Kr2 = red.sys
                    bound2 = red.error_bound
            acc = errs[2] <= sy["accuracy_tol"]
            rows.append(quantity_row("reduction_accurate", UNDEFINED if undecided else bool(acc), r,
                                     margin=abs(errs[2] / sy["accuracy_tol"] - 1), accuracy=res.tol_perf, evidence=(
                (f"not determined: the full-order controller to be reduced is not determined ({why}: "
                 f"{dk_summary(res)}); for that iterate: " if undecided else "") +
                f"||K - K_2||_inf / ||K||_inf = {errs[2]:.3g} (accurate if <= {sy['accuracy_tol']:g}), "
                f"3rd order {errs[3]:.3g}; a-priori bound 2 sum(tail HSV) = {bound2:.3g}, "
                f"||K||_inf = {linfnorm(K)[0]:.4g}; full order {K.nstates}, "
                f"{int(np.sum(np.linalg.eigvals(K.A).real > 0))} unstable poles")))
            wb = refined_grid(sy["bode_w_min"], sy["bode_w_max"], sy["bode_points"])
            d40 = np.max(np.abs(ss_freqresp(Kr2, wb) - ss_freqresp(K40, wb))) / np.max(np.abs(ss_freqresp(K40, wb)))
            rows.append(quantity_row("reduced_vs_eq40", float(d40), r, evidence=(
                "max over omega and entries of |K_2 - K_Eq40| / max |K_Eq40|; poles of K_2: " +
                ", ".join(f"{p:.3g}" for p in np.linalg.eigvals(Kr2.A)))))
            is_base = is_literal(r, rd)
            if is_base:
                controller = state_space_table(K)
                F, R = ss_freqresp(K, wb), ss_freqresp(Kr2, wb)
                E = ss_freqresp(K40, wb)
                for i in range(2):
                    for j in range(2):
                        bode.append(pd.DataFrame({"omega": wb, "entry": f"K{i + 1}{j + 1}", "full": np.abs(F[i, j]),
                                                  "reduced": np.abs(R[i, j]), "eq40": np.abs(E[i, j])}))
    return {"quantities": quantities_frame(rows), "history": pd.DataFrame(hist), "hsv": pd.DataFrame(hsv_rows),
            "controller": controller,
            "bode": pd.concat(bode, ignore_index=True) if bode else
            pd.DataFrame(columns=["omega", "entry", "full", "reduced", "eq40"])}
