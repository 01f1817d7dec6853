"""Benchmarks of replication.robust, side by side with their peers in one run.

    python benchmarks/run.py [workflow] [mu] [musyn] [--repeat N] [--out benchmarks/RESULTS.md]

A run of some of the sections (e.g. ``python benchmarks/run.py musyn``) keeps the other
sections of an existing RESULTS.json as they were, and the sections it ran say when and at
which commit they were recorded.

workflow  cold full replication (wall time, peak memory), a no-op rerun (goal: nothing
       reruns, < 3 s) and an incremental run after changing weights.W_u (goal: only its
       dependents rerun); goal for the cold run: < 2 minutes on 2 cores.
mu     mussv over 2,000 frequencies of a smooth 6x6 closed loop with two full 3x3
       blocks, against slycot.ab13md called point by point (goal: >= 5x faster,
       same upper bound to 1e-3).
robstab robstab on the paper's box (Eq. 44 literal loop at three dampings, Eq. 40 modal loop)
       against a Monte Carlo of 10^4 draws of the same box (benchmarks/robstab.py).
musyn  musyn against dkpy (PyPI) on Skogestad and Postlethwaite's distillation
       column robust-performance problem (Table 8.1; dkpy's own example), two
       full 2x2 blocks, 61 frequencies (goal: >= 5x faster, lower final peak mu).
       Both final controllers are checked by the same independent mu sweep
       (SLICOT AB13MD on the closed loop). musyn's K-steps call hinfsyn with its own
       hinf_options (rtol 1e-4, verified-norm step 5e-4), not hinfsyn's defaults.

Needs the benchmark extra: pip install -e '.[bench]'.
"""

import argparse
import datetime as dt
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

import control
import numpy as np
import slycot

from replication.robust import freqresp, hinfsyn, lft_lower, musyn, mussv

HERE = Path(__file__).resolve().parent


def machine():
    cpu = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = "unknown"
    try:
        kb = int(next(l for l in Path("/proc/meminfo").read_text().splitlines() if l.startswith("MemTotal")).split()[1])
        mem = f"{kb / 2 ** 20:.1f} GiB"
    except (OSError, StopIteration):
        pass
    versions = {}
    for pkg in ("numpy", "scipy", "control", "slycot", "dkpy", "cvxpy"):
        try:
            import importlib.metadata as md
            versions[pkg] = md.version(pkg)
        except Exception:
            versions[pkg] = "not installed"
    commit = subprocess.run(["git", "-C", str(HERE), "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip() or "unknown"
    dirty = subprocess.run(["git", "-C", str(HERE), "status", "--porcelain", "--", "../replication"],
                           capture_output=True, text=True).stdout.strip()
    commit += "-dirty" if dirty else ""
    return {"cpu": cpu, "cores": os.cpu_count(), "memory": mem, "python": platform.python_version(),
            "platform": platform.platform(), "versions": versions, "commit": commit,
            "OPENBLAS_CORETYPE": os.environ.get("OPENBLAS_CORETYPE", "unset"),
            "date": dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")}


def smooth_closed_loop(n_states=10, seed=2026):
    """A stable 6x6 system with well-separated, lightly damped modes (deterministic)."""
    rng = np.random.default_rng(seed)
    poles = []
    for k in range(n_states // 2):
        wn = 10 ** rng.uniform(-1, 2)
        z = rng.uniform(0.05, 0.5)
        poles.append(np.array([[-z * wn, wn * np.sqrt(1 - z * z)], [-wn * np.sqrt(1 - z * z), -z * wn]]))
    A = np.zeros((n_states, n_states))
    for k, blk in enumerate(poles):
        A[2 * k:2 * k + 2, 2 * k:2 * k + 2] = blk
    T = rng.standard_normal((n_states, n_states))
    A = T @ A @ np.linalg.inv(T)
    return control.ss(A, rng.standard_normal((n_states, 6)), rng.standard_normal((6, n_states)),
                      0.1 * rng.standard_normal((6, 6)))


def best_of(fn, repeat):
    times, out = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return min(times), out


def bench_mu(repeat):
    N = smooth_closed_loop()
    omega = np.logspace(-2, 3, 2000)
    H = freqresp(N, omega)
    blk = [[3, 3], [3, 3]]
    nblock, itype = np.array([3, 3]), np.array([2, 2])

    def point_by_point():
        return np.array([slycot.ab13md(H[:, :, k], nblock, itype)[0] for k in range(omega.size)])

    t_ab, ab = best_of(point_by_point, repeat)
    t_up, up = best_of(lambda: mussv(H, blk, lower=False), repeat)
    t_both, both = best_of(lambda: mussv(H, blk), repeat)
    rel = np.abs(up.upper - ab) / ab
    return {"frequencies": int(omega.size), "structure": blk,
            "ab13md_point_by_point_s": t_ab, "mussv_upper_s": t_up, "mussv_upper_lower_s": t_both,
            "speedup_upper": t_ab / t_up, "speedup_upper_lower": t_ab / t_both,
            "max_rel_diff_upper_vs_ab13md": float(rel.max()),
            "min_lower_over_upper": float(np.min(both.lower / both.upper)),
            "method": up.method}


def bench_musyn(repeat):
    import dkpy

    eg = dkpy.example_skogestad2006_p325()
    P = control.ss(eg["P"])
    omega = np.logspace(-3, 3, 61)
    blk = [[2, 2], [2, 2]]

    def independent_peak(K):
        CL = lft_lower(P, control.ss(K), 2, 2)
        stable = bool(np.max(np.linalg.eigvals(CL.A).real) < 0)
        return float(mussv(freqresp(CL, omega), blk, method="ab13md", lower=False).upper.max()), stable

    def ours(max_iter):
        return musyn(P, 2, 2, blk, omega, max_iter=max_iter, verbose=False)

    def theirs(n_iter):
        dk = dkpy.DkIterFixedOrder(controller_synthesis=dkpy.HinfSynSlicot(),
                                   structured_singular_value=dkpy.SsvLmiBisection(),
                                   d_scale_fit=dkpy.DScaleFitSlicot(), n_iterations=n_iter, fit_order=4)
        return dk.synthesize(P, 2, 2, omega, [dkpy.ComplexFullBlock(2, 2), dkpy.ComplexFullBlock(2, 2)])

    t_dk, dk_out = best_of(lambda: theirs(5), repeat)
    # Where dkpy's own mu (LMI bisection) peaks, on python-control's frequency response
    # (what dkpy uses) and on ours, against AB13MD on the same closed loop.
    N = dk_out[1]
    blocks = [dkpy.ComplexFullBlock(2, 2), dkpy.ComplexFullBlock(2, 2)]
    H_pc, H_ours = N(1j * omega), freqresp(N, omega)
    dk_mu_pc = dkpy.SsvLmiBisection().compute_ssv(H_pc, block_structure=blocks)[0]
    dk_mu_ours = dkpy.SsvLmiBisection().compute_ssv(H_ours, block_structure=blocks)[0]
    k = int(np.argmax(dk_mu_pc))
    ab_at_k = float(mussv(H_ours[:, :, k], blk, method="ab13md", lower=False).upper)
    sigma_at_k = float(np.linalg.svd(H_ours[:, :, k], compute_uv=False)[0])
    response_diff = float(np.max(np.abs(H_pc - H_ours)) / np.max(np.abs(H_ours)))
    t_5, r5 = best_of(lambda: ours(5), repeat)
    t_def, rdef = best_of(lambda: ours(12), repeat)
    # the weight modes hinfsyn shifts for SB10FD on this plant (verified on the plant as given)
    shifted = [complex(z) for z in hinfsyn(P, 2, 2, rtol=1e-4, margin=5e-4).shifted]
    dk_peak, dk_stable = independent_peak(dk_out[0])
    p5, s5 = independent_peak(r5.K)
    pdef, sdef = independent_peak(rdef.K)
    return {"problem": "Skogestad & Postlethwaite Table 8.1 (dkpy.example_skogestad2006_p325)",
            "frequencies": int(omega.size), "structure": blk,
            "hinf_options": {"rtol": 1e-4, "margin": 5e-4}, "hinf_shifted": [f"{z.real:.3g}" if z.imag == 0 else f"{z:.3g}" for z in shifted],
            "dkpy": {"settings": "DkIterFixedOrder(HinfSynSlicot, SsvLmiBisection, DScaleFitSlicot), "
                                 "5 iterations, fit order 4",
                     "seconds": t_dk, "reported_mu": float(np.max(dk_out[2])), "independent_peak_mu": dk_peak,
                     "stable": dk_stable, "controller_order": int(control.ss(dk_out[0]).nstates),
                     "own_mu_peak_omega": float(omega[k]), "own_mu_at_peak": float(dk_mu_pc[k]),
                     "own_mu_at_peak_on_our_response": float(dk_mu_ours[k]),
                     "own_mu_max_on_our_response": float(dk_mu_ours.max()),
                     "response_rel_diff": response_diff,
                     "ab13md_at_that_omega": ab_at_k, "sigma_max_at_that_omega": sigma_at_k},
            "ours_5_iterations": {"seconds": t_5, "peak_mu": r5.peak_mu, "independent_peak_mu": p5,
                                  "stable": s5, "controller_order": int(r5.K.nstates),
                                  "history": r5.history.round(5).to_dict("list")},
            "ours_default": {"seconds": t_def, "peak_mu": rdef.peak_mu, "independent_peak_mu": pdef,
                             "stable": sdef, "controller_order": int(rdef.K.nstates),
                             "iterations": int(len(rdef.history)),
                             "history": rdef.history.round(5).to_dict("list")},
            "speedup_same_iterations": t_dk / t_5, "speedup_default": t_dk / t_def}


#: Rules that depend on weights.W_u (the incremental run changes it) and rules that must not rerun.
W_U_DEPENDENTS = {"uncertainty", "mu", "synthesis", "montecarlo_chunk", "montecarlo_gather", "claims", "report",
                  "figure_fig06", "figure_fig10_13", "figure_fig15", "all"}
W_U_INDEPENDENT = {"modal", "plants", "controllers", "stability", "rootlocus", "timeresp", "pid"}


def bench_workflow(cores=2):
    """Cold full replication, a no-op rerun, and an incremental run after changing W_u."""
    import re
    import resource
    import shutil
    import tempfile
    repo = HERE.parent
    with tempfile.TemporaryDirectory(prefix="bench-wf-") as tmp:
        shutil.copytree(repo / "config", Path(tmp) / "config")
        cmd = [sys.executable, "-m", "replication.cli", "--cores", str(cores)]

        def run(*extra):
            t = time.perf_counter()
            p = subprocess.run(cmd + list(extra), cwd=tmp, capture_output=True, text=True)
            if p.returncode != 0:
                raise RuntimeError(p.stderr[-2000:])
            rules = set(re.findall(r"^(?:local)?rule (\w+):", p.stdout + p.stderr, flags=re.M))
            return time.perf_counter() - t, rules, p.stdout + p.stderr

        t_cold, rules_cold, _ = run()
        peak_kib = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
        t_noop, rules_noop, out_noop = run()
        t_inc, rules_inc, _ = run("--config", "weights.W_u=2.0")
    return {"cores": cores, "cold_s": t_cold, "cold_rules": len(rules_cold), "peak_rss_mib": peak_kib / 1024,
            "noop_s": t_noop, "noop_rules": sorted(rules_noop),
            "noop_nothing_to_do": "Nothing to be done" in out_noop,
            "incremental_s": t_inc, "incremental_rules": sorted(rules_inc),
            "incremental_only_dependents": rules_inc <= W_U_DEPENDENTS and not (rules_inc & W_U_INDEPENDENT)}


SECTIONS = ("workflow", "mu", "musyn", "robstab")


def recorded_line(results, name):
    """"Recorded ..." for a section recorded apart from the file's header (a run of some sections)."""
    m, r = results["machine"], results[name].get("recorded")
    if not r or (r["date"], r["commit"]) == (m["date"], m["commit"]):
        return []
    return [f"Recorded {r['date']} at commit `{r['commit']}` by `python benchmarks/run.py {name}` (this section "
            f"only, on the header's machine class), OPENBLAS_CORETYPE={r['OPENBLAS_CORETYPE']}; "
            + ", ".join(f"{k} {v}" for k, v in r["versions"].items()) + ".", ""]


def render(results):
    m = results["machine"]
    lines = ["# Benchmark results", "",
             f"Recorded {m['date']} at commit `{m['commit']}` by `python benchmarks/run.py`.", "",
             "## Machine", "",
             f"- CPU: {m['cpu']} ({m['cores']} cores), memory {m['memory']}",
             f"- {m['platform']}, Python {m['python']}, OPENBLAS_CORETYPE={m['OPENBLAS_CORETYPE']}",
             "- " + ", ".join(f"{k} {v}" for k, v in m["versions"].items()), ""]
    if "workflow" in results:
        r = results["workflow"]
        lines += ["## Workflow: cold, no-op and incremental runs", "",
                  f"`replicate --cores {r['cores']}` in a fresh directory with `config/config.yaml`.", "",
                  "| run | seconds | rules run | goal |", "| --- | ---: | --- | --- |",
                  f"| cold full replication | {r['cold_s']:.1f} | {r['cold_rules']} rules | < 120 s |",
                  f"| no-op rerun | {r['noop_s']:.2f} | {', '.join(r['noop_rules']) or 'none'} "
                  f"({'Nothing to be done' if r['noop_nothing_to_do'] else 'something reran'}) | nothing reruns, < 3 s |",
                  f"| incremental, `--config weights.W_u=2.0` | {r['incremental_s']:.1f} | "
                  f"{', '.join(r['incremental_rules'])} | only the dependents of W_u: "
                  f"{'yes' if r['incremental_only_dependents'] else 'NO'} |", "",
                  f"Peak resident memory of the largest process: {r['peak_rss_mib']:.0f} MiB.", ""]
    if "mu" in results:
        r = results["mu"]
        lines += ["## mu sweep: mussv vs slycot.ab13md point by point", "",
                  f"{r['frequencies']} frequencies of a smooth stable 6x6 system (10 states), structure "
                  f"{r['structure']} (two full 3x3 blocks). Best of the repeats.", "",
                  "| | seconds | speed-up |", "| --- | ---: | ---: |",
                  f"| slycot.ab13md, one call per frequency | {r['ab13md_point_by_point_s']:.3f} | 1.0 |",
                  f"| mussv, upper bound (`{r['method']}`) | {r['mussv_upper_s']:.3f} | {r['speedup_upper']:.1f}x |",
                  f"| mussv, upper and lower bounds | {r['mussv_upper_lower_s']:.3f} | {r['speedup_upper_lower']:.1f}x |",
                  "",
                  f"Largest relative difference of the upper bounds: {r['max_rel_diff_upper_vs_ab13md']:.2e} "
                  f"(goal 1e-3). Smallest lower/upper ratio: {r['min_lower_over_upper']:.6f}.", ""]
    if "musyn" in results:
        r = results["musyn"]
        d, o5, od = r["dkpy"], r["ours_5_iterations"], r["ours_default"]
        versions = r.get("recorded", m)["versions"]
        opts = r.get("hinf_options")
        k_steps = ([f"musyn's K-steps call hinfsyn with rtol {opts['rtol']:g} and verified-norm step "
                    f"{opts['margin']:g} (musyn's defaults)"
                    + (f"; hinfsyn shifts this plant's weight poles at {', '.join(r['hinf_shifted'])} to -1e-5 "
                       "for SB10FD and verifies each controller on the plant as given" if r.get("hinf_shifted") else "")
                    + ".", ""] if opts else [])
        lines += ["## musyn vs dkpy", ""] + recorded_line(results, "musyn") + [
                  f"{r['problem']}, structure {r['structure']}, {r['frequencies']} frequencies. The peak mu "
                  "of each final controller is recomputed by the same independent sweep (SLICOT AB13MD on "
                  "the closed loop); dkpy's own reported value is shown beside it.", ""] + k_steps + [
                  "| | iterations | seconds | speed-up | peak mu (independent) | reported | K order | stable |",
                  "| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |",
                  f"| dkpy {versions.get('dkpy')} ({d['settings']}) | 5 | {d['seconds']:.2f} | 1.0 | "
                  f"{d['independent_peak_mu']:.4f} | {d['reported_mu']:.4f} | {d['controller_order']} | {d['stable']} |",
                  f"| musyn, 5 iterations | 5 | {o5['seconds']:.2f} | {r['speedup_same_iterations']:.1f}x | "
                  f"{o5['independent_peak_mu']:.4f} | {o5['peak_mu']:.4f} | {o5['controller_order']} | {o5['stable']} |",
                  f"| musyn, defaults | {od['iterations']} | {od['seconds']:.2f} | {r['speedup_default']:.1f}x | "
                  f"{od['independent_peak_mu']:.4f} | {od['peak_mu']:.4f} | {od['controller_order']} | {od['stable']} |",
                  "",
                  f"dkpy's reported mu is the peak of its own LMI-bisection bound on python-control's frequency "
                  f"response: {d['own_mu_at_peak']:.4f} at {d['own_mu_peak_omega']:g} rad/s, where "
                  f"sigma-bar(N) = {d['sigma_max_at_that_omega']:.4g} and AB13MD gives "
                  f"{d['ab13md_at_that_omega']:.4f}. On this project's frequency response of the same closed "
                  f"loop (largest relative difference {d['response_rel_diff']:.1e}) dkpy's bound there is "
                  f"{d['own_mu_at_peak_on_our_response']:.4f} and its peak {d['own_mu_max_on_our_response']:.4f}: "
                  "the LMI bound is that sensitive, so the table compares the independent values.", ""]
    if "robstab" in results:
        from robstab import render_robstab
        lines += [render_robstab(results["robstab"])] + recorded_line(results, "robstab")
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("which", nargs="*", help="workflow, mu, musyn, robstab (default: all four)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--out", default=str(HERE / "RESULTS.md"))
    args = ap.parse_args(argv)
    which = args.which or list(SECTIONS)
    unknown = set(which) - set(SECTIONS)
    if unknown:
        ap.error(f"which: expected mu, musyn, robstab or workflow, got {', '.join(sorted(unknown))}")
    now = machine()
    results = {"machine": now}
    previous = Path(args.out).with_suffix(".json")
    if set(which) != set(SECTIONS) and previous.is_file():
        # keep the sections not run, and the header they were recorded under
        old = json.loads(previous.read_text())
        results = {"machine": old["machine"], **{k: old[k] for k in SECTIONS if k in old and k not in which}}
    if "workflow" in which:
        results["workflow"] = {**bench_workflow(), "recorded": now}
        print(json.dumps(results["workflow"], indent=1))
    if "mu" in which:
        results["mu"] = {**bench_mu(args.repeat), "recorded": now}
        print(json.dumps(results["mu"], indent=1))
    if "robstab" in which:
        from robstab import bench_robstab
        results["robstab"] = {**bench_robstab(), "recorded": now}
    if "musyn" in which:
        results["musyn"] = {**bench_musyn(args.repeat), "recorded": now}
        print(json.dumps({k: v for k, v in results["musyn"].items() if k not in ("ours_5_iterations", "ours_default")}, indent=1, default=str))
    Path(args.out).write_text(render(results))
    Path(args.out).with_suffix(".json").write_text(json.dumps(results, indent=1, default=str))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
