"""robstab on the paper's box against a Monte Carlo of the same box (issue 11).

For Eq. 44 in the literal loop (unity feedback of G(s) of Eq. 41, printed parameters) at each
damping, and Eq. 40 on the damped modal loop: robstab's seconds and margin bounds, against
10^4 uniform draws of the +-25 % box of Eq. 37 built the way the Monte Carlo stage builds them
(PlantParameters -> plant_ss -> python-control feedback -> eigenvalues): seconds, the fraction
stable and the least stable draw (largest real part of the closed-loop poles).

    python benchmarks/robstab.py [--draws 10000]

Imported by benchmarks/run.py (section ``robstab``).
"""

import argparse
import json
import sys
import time
from dataclasses import replace

import control
import numpy as np

from replication.analysis.loops import SUM
from replication.model.plant import PlantParameters, plant_ss
from replication.stages.chain import published_controllers
from replication.analysis.uncertain_loops import closed_loop, uncertain_loop
from replication.robust import robstab

PRINTED = PlantParameters([1.15, 2.68], [0.83, -0.45], [10.2, 104.1])
BOX = 0.25
CASES = [("eq44", "literal", 0.0), ("eq44", "literal", 0.005), ("eq44", "literal", 0.02), ("eq40", "modal", 0.005)]


def monte_carlo(nominal, K, loop, n, seed=2026):
    """(seconds, fraction stable, largest max Re of the poles) over n uniform draws of the box."""
    rng = np.random.default_rng(seed)
    f = rng.uniform(1 - BOX, 1 + BOX, size=(n, 3, nominal.n_modes))
    t0 = time.perf_counter()
    worst, stable = -np.inf, 0
    I2 = control.ss([], [], [], np.eye(2))
    for k in range(n):
        p = replace(nominal, beta=nominal.beta * f[k, 0], eta=nominal.eta * f[k, 1], omega=nominal.omega * f[k, 2])
        G = plant_ss(p) if loop == "literal" else plant_ss(p) * control.ss([], [], [], SUM)
        a = np.linalg.eigvals(control.feedback(I2, G * K).A).real.max()
        worst = max(worst, a)
        stable += a < -1e-9 * 110
    return time.perf_counter() - t0, stable / n, float(worst)


def bench_robstab(draws=10000):
    out = []
    omega = np.logspace(-2, 4, 120)
    for name, loop, zeta in CASES:
        nominal = replace(PRINTED, zeta=zeta)
        K = published_controllers()[name]
        t0 = time.perf_counter()
        U = closed_loop(uncertain_loop(loop, nominal, BOX), K)
        res = robstab(U, omega=omega)
        t_rs = time.perf_counter() - t0
        t_mc, frac, worst = monte_carlo(nominal, K, loop, draws)
        out.append({"controller": name, "loop": loop, "zeta": zeta, "robstab_seconds": t_rs,
                    "margin_lower": res.margin[0], "margin_upper": res.margin[1],
                    "gap": res.margin[1] / res.margin[0] if res.margin[0] > 0 else float("inf"),
                    "peak_frequency": res.peak_frequency, "crossing_frequency": res.frequency,
                    "repetitions": dict(res.structure), "mc_draws": draws, "mc_seconds": t_mc,
                    "mc_fraction_stable": frac, "mc_least_stable_max_real": worst})
        print(json.dumps(out[-1]), flush=True)
    return {"cases": out}


def render_robstab(r):
    lines = ["## robstab vs Monte Carlo on the box of Eq. 37", "",
             "Printed plant parameters, +-25 % box (six real parameters; the LFT repeats each omega-bar_i twice). "
             "robstab: certified lower end (1 / mixed-mu peak, repetitions as independent real scalars), "
             "substitution-confirmed upper end. Monte Carlo: uniform draws built as the Monte Carlo stage builds them.",
             "", "| controller, loop, zeta | robstab s | margin (lower, upper) | upper / lower | MC draws | MC s | "
             "MC fraction stable | least stable draw, max Re p |", "| --- | ---: | --- | ---: | ---: | ---: | ---: | ---: |"]
    for c in r["cases"]:
        lines.append(f"| {c['controller']}, {c['loop']}, {c['zeta']:g} | {c['robstab_seconds']:.2f} | "
                     f"({c['margin_lower']:.4g}, {c['margin_upper']:.4g}) | {c['gap']:.3g} | {c['mc_draws']} | "
                     f"{c['mc_seconds']:.2f} | {c['mc_fraction_stable']:.4f} | {c['mc_least_stable_max_real']:.3g} |")
    lines += ["", "An unstable draw always lies beyond the certified lower end (tests/test_realbox.py); a margin "
              "upper end above 1 with every draw stable is consistent with a box that is robustly stable but not "
              "certified so: the gap is the conservatism of the mixed-mu bound near the lightly damped poles.", ""]
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--draws", type=int, default=10000)
    args = ap.parse_args(argv)
    r = bench_robstab(args.draws)
    print(render_robstab(r))
    return 0


if __name__ == "__main__":
    sys.exit(main())
