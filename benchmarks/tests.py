"""The README's test command and its parts, timed (issue 25): medians of ``--repeat`` runs.

    python benchmarks/tests.py [--repeat 3] [--label NAME] [--out benchmarks/tests.json]

Rows: ``pytest`` (the README's Quick start command: everything but ``-m slow``, on every core with
pytest-xdist, the shared fast-configuration run included) and ``pytest --no-fast-run`` (the engine,
model, stage and claims tests alone). Each run is a fresh ``python -m pytest -q -p no:cacheprovider`` in
this checkout; its wall time, the pass/fail summary and the machine are recorded in ``--out`` (JSON, one
record per ``--label``). A benchmark, not a timed test: run it alone on the machine.
"""

import argparse
import datetime
import json
import os
import platform
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
ROWS = {"pytest": [], "pytest --no-fast-run": ["--no-fast-run"]}


def one(extra):
    t = time.perf_counter()
    p = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *extra], cwd=REPO,
                       capture_output=True, text=True)
    seconds = time.perf_counter() - t
    summary = (p.stdout.strip().splitlines() or [""])[-1]
    if p.returncode != 0:
        raise RuntimeError(f"pytest {' '.join(extra)} failed (exit {p.returncode}): {summary}")
    return seconds, re.sub(r"=+", "", summary).strip()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--label", default="after")
    ap.add_argument("--out", type=Path, default=HERE / "tests.json")
    args = ap.parse_args(argv)
    commit = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip()
    rec = {"label": args.label, "commit": commit, "cpus": os.cpu_count(), "machine": platform.platform(),
           "recorded": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"), "rows": {}}
    for name, extra in ROWS.items():
        runs = [one(extra) for _ in range(args.repeat)]
        rec["rows"][name] = {"seconds": [round(s, 2) for s, _ in runs],
                             "median_s": round(statistics.median(s for s, _ in runs), 2), "summary": runs[-1][1]}
        print(name, rec["rows"][name], flush=True)
    old = json.loads(args.out.read_text()) if args.out.exists() else []
    args.out.write_text(json.dumps([r for r in old if r["label"] != args.label] + [rec], indent=1) + "\n")


if __name__ == "__main__":
    main()
