"""musyn with real parametric uncertainty: complex-cover DK iteration (``mixed=False``, the real
blocks scaled like complex ones in the K-step) against D,G-K iteration (``mixed=True``).

Both designs are judged by the same analysis: the peak over omega of the mixed-mu upper bound of
the TRUE closed loop F_L(P, K), real blocks real (``musyn``'s ``peak_mu``, ``mu_peak``). Each
problem is a SISO loop G0 = 4 / ((s + a)(s + 2)) with performance block [W_P S; W_U K S]
(W_P = (0.5 s + 1) / (s + 1e-3), W_U = 0.1):

* ``gain80``: input gain k in [0.2, 1.8] (blk [[-1, 0], [1, 2]]; the test problem of
  tests/robust/test_musyn_mixed.py);
* ``gain50``: input gain k in [0.5, 1.5];
* ``gain_sensor``: one gain k in [0.4, 1.6] at the actuator and at the sensor (a real scalar repeated
  twice, blk [[-2, 0], [1, 2]]; complex DK, which refuses repeated scalars, designs on the cover
  [[-1, 0], [-1, 0], [1, 2]] and its controller is analysed with the repeated structure);
* ``gain_pole``: input gain k in [0.5, 1.5] and pole a in [0.5, 1.5] (blk [[-1, 0], [-1, 0], [1, 2]]);
* ``gain_complex``: input gain k in [0.4, 1.6] and a complex input multiplicative uncertainty
  W_I = (s + 0.2) / (0.5 s + 1) (blk [[-1, 0], [1, 1], [1, 2]]).

    python benchmarks/musyn_mixed.py [--max-iter 12] [--only NAME ...] [--variants complex all_complex mixed]
                                     [--json out.json]

Prints a table of seconds, peak mixed mu, iterations, best iteration and controller order, for three
designs: ``mixed=False`` (the existing DK: real blocks real in the analysis, scaled like complex ones in
the K-step), DK with every real scalar replaced by a complex one (analysis too; a textbook complex
cover), and ``mixed=True``. Every controller's peak is that of the true structure.
"""

import argparse
import json
import time

import control
import numpy as np

from replication.robust import musyn
from replication.robust.dgk import split_structure
from replication.robust.dk import _analyse

OMEGA = np.logspace(-3, 3, 120)


def plant(r_gain, r_sensor=0.0, r_pole=0.0, complex_input=False):
    """Generalised plant: inputs [w (one per uncertainty channel); d; u], outputs [z; z_p; z_u; y]."""
    Wp = control.ss(control.tf([0.5, 1.0], [1.0, 1e-3]))
    Wu = control.ss(control.tf([0.1], [1.0]))
    WI = control.ss(control.tf([1.0, 0.2], [0.5, 1.0]))
    G2 = control.ss(control.tf([4.0], [1.0, 2.0]))
    # 1 / (s + a), a = 1 + r_pole delta: x' = -x - w_a + v, z_a = r_pole x
    Ga = control.ss([[-1.0]], [[1.0, -1.0]], [[1.0], [r_pole]], np.zeros((2, 2)),
                    inputs=["v", "wa"], outputs=["xa", "za"])
    parts = [Ga,
             control.ss(G2.A, G2.B, G2.C, G2.D, inputs=["xa"], outputs=["yg"]),
             control.summing_junction(["u", "wk", "wc"] if complex_input else ["u", "wk"], "v"),
             control.ss([], [], [], [[r_gain]], inputs=["u"], outputs=["zk"]),
             control.summing_junction(["yg", "d"], "yp"),
             control.ss([], [], [], [[r_sensor]], inputs=["yp"], outputs=["zs"]),
             control.summing_junction(["yp", "ws"], "ym"),
             control.ss(Wp.A, Wp.B, Wp.C, Wp.D, inputs=["yp"], outputs=["zp"]),
             control.ss(Wu.A, Wu.B, Wu.C, Wu.D, inputs=["u"], outputs=["zu"]),
             control.ss([], [], [], [[-1.0]], inputs=["ym"], outputs=["y"])]
    if complex_input:
        parts.append(control.ss(WI.A, WI.B, WI.C, WI.D, inputs=["u"], outputs=["zc"]))
    w, z, blk = ["wk"], ["zk"], [[-1, 0]]
    if r_sensor:
        w, z, blk = ["wk", "ws"], ["zk", "zs"], [[-2, 0]]
    if r_pole:
        w, z, blk = w + ["wa"], z + ["za"], blk + [[-1, 0]]
    if complex_input:
        w, z, blk = w + ["wc"], z + ["zc"], blk + [[1, 1]]
    P = control.interconnect(parts, inputs=w + ["d", "u"], outputs=z + ["zp", "zu", "y"])
    return control.ss(P.A, P.B, P.C, P.D), blk + [[1, 2]]


PROBLEMS = {
    "gain80": dict(r_gain=0.8),
    "gain50": dict(r_gain=0.5),
    "gain_sensor": dict(r_gain=0.6, r_sensor=0.6),
    "gain_pole": dict(r_gain=0.5, r_pole=0.5),
    "gain_complex": dict(r_gain=0.6, complex_input=True),
}


def run(name, max_iter, variants=("complex", "mixed", "all_complex")):
    P, blk = plant(**PROBLEMS[name])
    out = {"problem": name, "blk": blk}
    split = split_structure(blk)[1].tolist()
    all_complex = [[1, 1] if b == [-1, 0] else b for b in split]
    for variant in variants:
        mixed = variant == "mixed"
        design_blk = {"mixed": blk, "complex": split, "all_complex": all_complex}[variant]
        t0 = time.perf_counter()
        # complex DK refuses repeated scalars: it designs on the cover with the repetitions independent,
        # and its controller is then analysed with the repeated structure like the D,G-K design's;
        # "all_complex" designs with every real scalar replaced by a complex one (analysis too)
        r = musyn(P, 1, 1, design_blk, OMEGA, mixed=mixed, max_iter=max_iter, verbose=False)
        peak, peak_w = r.peak_mu, r.peak_omega
        if design_blk != blk:
            _, _, pk = _analyse(P, r.K, 1, 1, blk, OMEGA)
            peak, peak_w = pk.upper, pk.frequency
        sec = time.perf_counter() - t0
        out[variant] = dict(
            seconds=sec, peak_mu=float(peak), peak_omega=float(peak_w),
            iterations=int(len(r.history)), best_iteration=int(r.best_iteration), k_order=int(r.K.nstates),
            converged=bool(r.converged), stopped=r.stopped,
            peaks=[float(v) for v in r.history["peak_mu"]], design_peak_mu=float(r.peak_mu))
    return out


LABELS = {"complex": "DK, mixed=False", "all_complex": "DK, reals as complex", "mixed": "D,G-K, mixed=True"}


def table(results):
    lines = ["| problem | blk | design | peak mixed mu | (design's own peak) | seconds | iterations (best) | K order |"
             " vs mixed=False |",
             "|---|---|---|---:|---:|---:|---:|---:|---:|"]
    for r in results:
        ref = r["complex"]["peak_mu"] if "complex" in r else float("nan")
        for v in ("complex", "all_complex", "mixed"):
            if v not in r:
                continue
            c = r[v]
            lines.append(f"| {r['problem']} | {r['blk']} | {LABELS[v]} | {c['peak_mu']:.4f} | "
                         f"{c['design_peak_mu']:.4f} | {c['seconds']:.1f} | {c['iterations']} ({c['best_iteration']}) | "
                         f"{c['k_order']} | {c['peak_mu'] / ref:.3f} |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max-iter", type=int, default=12)
    ap.add_argument("--only", nargs="*", default=None)
    ap.add_argument("--json", default=None)
    ap.add_argument("--variants", nargs="*", default=["complex", "all_complex", "mixed"])
    a = ap.parse_args()
    names = a.only or list(PROBLEMS)
    results = []
    for n in names:
        results.append(run(n, a.max_iter, a.variants))
        print(json.dumps(results[-1]), flush=True)
    print(table(results))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
