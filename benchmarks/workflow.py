"""Workflow speed (issue 12): cold, no-op and incremental runs, per-rule times, profiles, imports.

    python benchmarks/workflow.py [--label NAME] [--repeat 3] [--cores 2] [--configfile FILE]
                                  [--repo CHECKOUT] [--python INTERPRETER] [--profile] [--imports]
                                  [--out benchmarks/workflow.json]

Each run is ``python -m replication.cli --cores N`` in a fresh temporary folder holding only the
configuration, with the package and the Snakefile of ``--repo`` (default: this checkout; another
checkout, e.g. a ``git worktree`` of an earlier commit, measures "before" on the same machine), run
by ``--python`` (default: this interpreter; another environment's, e.g. one made by the README's
``pip install -e .`` alone, measures what a user's install pays: Snakemake imports every installed
executor plugin when it starts, and the test extras install the SLURM one):

- **cold**: a full replication from nothing, ``--repeat`` times, each in its own folder;
- **no-op**: a rerun of a finished folder (nothing to be done), ``--repeat`` times;
- **incremental**: a copy of a finished folder rerun with ``--config weights.W_u=2.0`` (one
  configuration value that a subset of the rules depends on), ``--repeat`` times, each on a fresh copy.

The medians are recorded, with every run's time. The per-rule table is the median over the cold
runs of each job's wall time from its Snakemake ``benchmark:`` file (every rule has one).
``--profile`` reruns every job script of one
extra cold run under cProfile (Snakemake's ``--skip-script-cleanup`` keeps the scripts) and writes
the top 25 functions by cumulative and by own time to ``benchmarks/profiles/<rule>.txt``.
``--imports`` records ``python -X importtime`` of each job script's imports (the start-up every job
pays) to ``benchmarks/profiles/imports-<label>.txt``.

Results are kept in ``--out`` (JSON, one record per ``--label``) and the section between the markers
in ``benchmarks/RESULTS.md`` is rewritten from every record there. A benchmark, not a timed test.
"""

import argparse
import csv
import datetime
import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
BEGIN, END = "<!-- begin benchmarks/workflow.py -->", "<!-- end benchmarks/workflow.py -->"
#: Rules that must not rerun after ``weights.W_u`` changes (they do not read it).
W_U_INDEPENDENT = {"modal", "plants", "controllers", "stability", "rootlocus", "timeresp", "pid", "realbox",
                   "redesign", "figure_redesign"}


def _env(repo):
    env = dict(os.environ)
    env["PYTHONPATH"] = str(repo) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return env


def run_workflow(repo, workdir, cores, *extra, python=sys.executable):
    """One ``replicate`` run in ``workdir`` by interpreter ``python``: (seconds, jobs run, combined output)."""
    cmd = [str(python), "-m", "replication.cli", "--cores", str(cores), *extra]
    t = time.perf_counter()
    p = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, env=_env(repo))
    dt = time.perf_counter() - t
    out = p.stdout + p.stderr
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} in {workdir}: exit {p.returncode}\n{out[-3000:]}")
    jobs = re.findall(r"^(?:local)?rule (\w+):", out, flags=re.M)
    return dt, jobs, out


def rule_times(workdir):
    """{job name: wall seconds} from the ``results/benchmarks/*.tsv`` files of a finished run."""
    times = {}
    for f in sorted((Path(workdir) / "results" / "benchmarks").glob("*.tsv")):
        with open(f) as fh:
            rows = list(csv.DictReader(fh, delimiter="\t"))
        if rows:
            times[f.stem] = float(rows[-1]["s"])
    return times


def fresh(tmp, name, configfile):
    d = Path(tmp) / name
    (d / "config").mkdir(parents=True)
    shutil.copy(configfile, d / "config" / "config.yaml")
    return d


def executor_plugins(python):
    """The Snakemake executor plugins installed for interpreter ``python`` (Snakemake imports each at start)."""
    code = ("import pkgutil; print(' '.join(sorted(m.name for m in pkgutil.iter_modules() "
            "if m.name.startswith('snakemake_executor_plugin_'))))")
    p = subprocess.run([str(python), "-c", code], capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"--python {python}: cannot run it ({p.stderr.strip()[-300:]})")
    return p.stdout.split()


def measure(repo, configfile, cores, repeat, python=sys.executable):
    """Cold, no-op and incremental runs (``repeat`` each)."""
    rec = {"cold_s": [], "noop_s": [], "incremental_s": [], "rules": {}}
    with tempfile.TemporaryDirectory(prefix="bench-workflow-") as tmp:
        finished = None
        for i in range(repeat):
            d = fresh(tmp, f"cold{i}", configfile)
            dt, jobs, _ = run_workflow(repo, d, cores, python=python)
            rec["cold_s"].append(dt)
            rec["cold_jobs"] = len(jobs)
            for k, v in rule_times(d).items():
                rec["rules"].setdefault(k, []).append(v)
            if finished is None:
                finished = d
            else:
                shutil.rmtree(d)
        for i in range(repeat):
            dt, jobs, out = run_workflow(repo, finished, cores, python=python)
            rec["noop_s"].append(dt)
            rec["noop_jobs"] = sorted(set(jobs))
            rec["noop_nothing_to_do"] = "Nothing to be done" in out
        for i in range(repeat):
            d = Path(tmp) / f"inc{i}"
            shutil.copytree(finished, d, symlinks=True)
            dt, jobs, _ = run_workflow(repo, d, cores, "--config", "weights.W_u=2.0", python=python)
            rec["incremental_s"].append(dt)
            rec["incremental_jobs"] = sorted(set(jobs))
            shutil.rmtree(d)
    rec["incremental_only_dependents"] = not (set(rec["incremental_jobs"]) & W_U_INDEPENDENT)
    for k in ("cold_s", "noop_s", "incremental_s"):
        rec[k.replace("_s", "_median_s")] = statistics.median(rec[k])
    rec["rules_median_s"] = {k: statistics.median(v) for k, v in rec["rules"].items()}
    return rec


def profile(repo, configfile, cores, outdir):
    """One cold run keeping its job scripts, then each script rerun under cProfile in that folder."""
    import pstats
    outdir.mkdir(parents=True, exist_ok=True)
    summary = {}
    with tempfile.TemporaryDirectory(prefix="bench-profile-") as tmp:
        d = fresh(tmp, "run", configfile)
        run_workflow(repo, d, cores, "--", "--skip-script-cleanup")
        for script in sorted((d / ".snakemake" / "scripts").glob("*.py")):
            rule = script.name.split(".", 1)[1][: -len(".py")]
            prof = Path(tmp) / f"{rule}.prof"
            t = time.perf_counter()
            p = subprocess.run([sys.executable, "-m", "cProfile", "-o", str(prof), str(script)], cwd=d,
                               capture_output=True, text=True, env=_env(repo))
            dt = time.perf_counter() - t
            if p.returncode != 0:
                raise RuntimeError(f"profiling {script.name}: exit {p.returncode}\n{p.stderr[-2000:]}")
            name = rule if rule not in summary else f"{rule}_{sum(k.startswith(rule) for k in summary)}"
            summary[name] = dt
            with open(outdir / f"{name}.txt", "w") as fh:
                fh.write(f"# cProfile of rule {rule} ({script.name}), {dt:.2f} s under the profiler, "
                         f"{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC\n\n")
                st = pstats.Stats(str(prof), stream=fh)
                st.strip_dirs()
                for key in ("cumulative", "tottime"):
                    fh.write(f"## top 25 by {key}\n")
                    st.sort_stats(key).print_stats(25)
    return summary


def import_times(repo, outdir, label):
    """``python -X importtime`` of each job script's imports: the start-up each job pays."""
    outdir.mkdir(parents=True, exist_ok=True)
    rows = []
    base = subprocess.run([sys.executable, "-X", "importtime", "-c", "pass"], capture_output=True, text=True,
                          env=_env(repo))
    floor = _importtime_total(base.stderr)
    lines = [f"# python -X importtime of each job script's import lines (interpreter alone: {floor:.3f} s)", ""]
    for script in sorted((Path(repo) / "workflow" / "scripts").glob("*.py")):
        imports = [ln for ln in script.read_text().splitlines() if re.match(r"(from \S+ )?import ", ln)]
        code = "\n".join(imports)
        t = time.perf_counter()
        p = subprocess.run([sys.executable, "-X", "importtime", "-c", code], capture_output=True, text=True,
                           env=_env(repo), cwd=repo)
        wall = time.perf_counter() - t
        if p.returncode != 0:
            raise RuntimeError(f"importing {script.name}: {p.stderr[-1000:]}")
        total = _importtime_total(p.stderr)
        top = _importtime_top(p.stderr, 8)
        heavy = sorted({m.split(".")[0] for m, _, _, _ in _importtime_entries(p.stderr)}
                       & {"matplotlib", "scipy", "control", "pandas", "slycot", "jinja2", "jsonschema"})
        rows.append({"script": script.stem, "import_s": total, "wall_s": wall, "heavy": heavy})
        lines.append(f"## {script.stem}: {total:.3f} s of imports, {wall:.3f} s wall; top-level packages: "
                     f"{', '.join(heavy)}")
        lines += [f"    {s:8.3f} s  {m}" for m, s in top]
        lines.append("")
    (outdir / f"imports-{label}.txt").write_text("\n".join(lines))
    return rows


def _importtime_entries(text):
    out = []
    for ln in text.splitlines():
        m = re.match(r"import time:\s+(\d+) \|\s+(\d+) \|(\s*)(\S+)", ln)
        if m:
            out.append((m.group(4), int(m.group(1)) / 1e6, int(m.group(2)) / 1e6, len(m.group(3))))
    return out


def _importtime_total(text):
    return sum(self_s for _, self_s, _, _ in _importtime_entries(text))


def _importtime_top(text, n):
    """The top-level imports (least indented) by cumulative time."""
    e = _importtime_entries(text)
    if not e:
        return []
    indent = min(x[3] for x in e)
    return sorted(((m, cum) for m, _, cum, ind in e if ind == indent), key=lambda x: -x[1])[:n]


def machine():
    import numpy
    import scipy
    cpu = "unknown"
    try:
        for ln in open("/proc/cpuinfo"):
            if ln.startswith("model name"):
                cpu = ln.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return (f"{cpu} ({os.cpu_count()} cores), {platform.platform()}, Python {platform.python_version()}, "
            f"numpy {numpy.__version__}, scipy {scipy.__version__}")


def git_head(repo):
    p = subprocess.run(["git", "-C", str(repo), "rev-parse", "--short", "HEAD"], capture_output=True, text=True)
    dirty = subprocess.run(["git", "-C", str(repo), "status", "--porcelain", "--untracked-files=no", "--", ".",
                            ":(exclude)benchmarks"], capture_output=True, text=True).stdout.strip()
    return p.stdout.strip() + ("+changes" if dirty else "")


def render(records):
    """The RESULTS.md section: one table of the runs and one of the rules, a column per record."""
    labels = list(records)
    out = [BEGIN, "## Workflow speed: cold, no-op and incremental runs (issues 12 and 25)", "",
           "`python benchmarks/workflow.py --label NAME`: medians of `--repeat` runs of `replicate --cores 2` "
           "in fresh folders (see the script's docstring). Goals (issue 25): cold <= 60 s, no-op <= 1.5 s, "
           "incremental after `weights.W_u` <= 20 s (issue 12's were cold <= 20 s, no-op <= 1.5 s).", ""]
    for lb in labels:
        r = records[lb]
        plugins = r.get("executor_plugins")
        env = ("" if plugins is None else
               f"; Snakemake executor plugins installed: {', '.join(plugins) if plugins else 'none'}")
        out.append(f"- **{lb}**: commit `{r['commit']}`, config `{r['configfile']}`, {r['repeat']} runs each, "
                   f"recorded {r['recorded']}; {r['machine']}{env}")
    out += ["", "| run | " + " | ".join(labels) + " |", "| --- |" + " ---: |" * len(labels)]

    def cell(r, k):
        return f"{r[k.replace('_s', '_median_s')]:.2f} s ({', '.join(f'{x:.1f}' for x in r[k])})"
    out.append("| cold full replication | " + " | ".join(cell(records[lb], "cold_s") for lb in labels) + " |")
    out.append("| no-op rerun | " + " | ".join(
        cell(records[lb], "noop_s") + ("" if records[lb]["noop_nothing_to_do"] else " (jobs ran!)")
        for lb in labels) + " |")
    out.append("| incremental, `weights.W_u=2.0` | " + " | ".join(
        cell(records[lb], "incremental_s") + f", {len(records[lb]['incremental_jobs'])} rules"
        + ("" if records[lb]["incremental_only_dependents"] else " (independent rules reran!)")
        for lb in labels) + " |")
    out.append("| sum of the rules' times (CPU-bound work) | " + " | ".join(
        f"{sum(records[lb]['rules_median_s'].values()):.1f} s" for lb in labels) + " |")
    rules = sorted({k for lb in labels for k in records[lb]["rules_median_s"]},
                   key=lambda k: -max(records[lb]["rules_median_s"].get(k, 0) for lb in labels))
    out += ["", "Per-rule wall time (median over the cold runs, seconds, from each rule's `benchmark:` file; "
            "jobs of one rule listed apart):", "", "| rule | " + " | ".join(labels) + " |",
            "| --- |" + " ---: |" * len(labels)]
    for k in rules:
        out.append(f"| {k} | " + " | ".join(
            f"{records[lb]['rules_median_s'][k]:.2f}" if k in records[lb]["rules_median_s"] else "–"
            for lb in labels) + " |")
    for lb in labels:
        imp = records[lb].get("imports")
        if imp:
            out += ["", f"Start-up of each job script ({lb}: `python -X importtime` of its imports, seconds; the "
                    f"detail is in `benchmarks/profiles/imports-{lb}.txt`):", "",
                    "| script | imports | wall | heavy packages |", "| --- | ---: | ---: | --- |"]
            out += [f"| {r['script']} | {r['import_s']:.3f} | {r['wall_s']:.3f} | {', '.join(r['heavy'])} |"
                    for r in imp]
    out.append(END)
    return "\n".join(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--label", default="current")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--repo", type=Path, default=HERE.parent)
    ap.add_argument("--configfile", type=Path, default=None)
    ap.add_argument("--python", type=Path, default=Path(sys.executable),
                    help="interpreter (environment) that runs the workflow")
    ap.add_argument("--profile", action="store_true", help="cProfile every job (one extra cold run)")
    ap.add_argument("--imports", action="store_true", help="python -X importtime of every job script")
    ap.add_argument("--no-runs", action="store_true", help="skip the cold/no-op/incremental runs")
    ap.add_argument("--out", type=Path, default=HERE / "workflow.json")
    ap.add_argument("--results", type=Path, default=HERE / "RESULTS.md")
    ns = ap.parse_args(argv)
    if ns.repeat < 1:
        ap.error(f"--repeat: expected an integer >= 1, got {ns.repeat}")
    repo = ns.repo.resolve()
    configfile = (ns.configfile or repo / "config" / "config.yaml").resolve()
    if not (repo / "Snakefile").is_file():
        ap.error(f"--repo: expected a checkout with a Snakefile, got {repo}")
    if not configfile.is_file():
        ap.error(f"--configfile: no such file {configfile}")
    if not ns.python.is_file():
        ap.error(f"--python: expected an interpreter, got {ns.python} (no such file)")
    records = json.loads(ns.out.read_text()) if ns.out.is_file() else {}
    now = f"{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC"
    rec = records.get(ns.label, {}) if ns.no_runs else {}
    records[ns.label] = rec

    def save():                                       # after each step: a later failure loses nothing
        ns.out.write_text(json.dumps(records, indent=1) + "\n")
    if not ns.no_runs:
        rec.update({"commit": git_head(repo), "configfile": configfile.name, "repeat": ns.repeat,
                    "recorded": now, "machine": machine(), "executor_plugins": executor_plugins(ns.python)})
        rec.update(measure(repo, configfile, ns.cores, ns.repeat, python=ns.python))
        save()
    if ns.imports:
        rec["imports"] = import_times(repo, HERE / "profiles", ns.label)
        rec["imports_recorded"] = f"{now}, commit {git_head(repo)}"
        save()
    if ns.profile:
        rec["profile_s"] = profile(repo, configfile, ns.cores, HERE / "profiles")
        rec["profile_recorded"] = f"{now}, commit {git_head(repo)}"
    save()
    text = ns.results.read_text() if ns.results.is_file() else "# Benchmark results\n"
    section = render({k: v for k, v in records.items() if "cold_median_s" in v})
    if BEGIN in text and END in text:
        text = text[: text.index(BEGIN)] + section + text[text.index(END) + len(END):]
    else:
        text = text.rstrip("\n") + "\n\n" + section + "\n"
    ns.results.write_text(text)
    print(json.dumps({k: rec.get(k) for k in ("cold_median_s", "noop_median_s", "incremental_median_s")}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
