"""Kernel independence (issue 22): the table of BLAS kernels x threads x statuses for benchmarks/RESULTS.md.

Each argument is NAME=RESULTS_DIR, a full replication's results folder (e.g. from tools/kernel-check.sh's
artifacts/kernels/); the first is the reference. For each run: the kernel and thread count threadpoolctl
recorded beside it (NAME.threadpoolctl.json, when present), the status counts, and against the reference the
changed statuses, changed verdicts and moved values (`replicate diff`'s strict rule), and the redesign's
conclusions (largest box, undecided box, orders, spec and budget verdicts).

    python benchmarks/kernels.py default=artifacts/kernels/default PRESCOTT=artifacts/kernels/PRESCOTT
"""

import json
import sys
from pathlib import Path

import pandas as pd

from replication.claims.diff import diff_claims, diff_verdicts, read_claims, read_verdicts

REDESIGN = ("largest_box", "undecided_box", "order", "spec_met", "within_budget", "nominal_stability")


def _kernel(path):
    rec = Path(str(path) + ".threadpoolctl.json")
    if not rec.exists():
        return "", ""
    libs = [x for x in json.loads(rec.read_text()) if x.get("internal_api") == "openblas"]
    return (libs[0].get("architecture", "") if libs else ""), (libs[0].get("num_threads", "") if libs else "")


def _redesign(results):
    s = pd.read_csv(Path(results) / "redesign" / "summary.csv")
    s = s[s["quantity"].isin(REDESIGN)]
    return "; ".join(f"{r.design}.{r.quantity}={r.text if isinstance(r.text, str) and r.text else f'{r.value:.4g}'}"
                     for r in s.itertuples())


def main(argv):
    runs = [a.split("=", 1) for a in argv]
    if not runs or any(len(r) != 2 for r in runs):
        sys.exit("usage: kernels.py NAME=RESULTS_DIR [NAME=RESULTS_DIR ...]")
    ref_name, ref = runs[0]
    a, va = read_claims(ref), read_verdicts(ref)
    ref_redesign = _redesign(ref)
    print("| run | kernel (threadpoolctl) | threads | rows | reproduced / close / discrepant / contradicted / "
          "not determinable | vs " + ref_name + ": statuses changed | verdicts changed | values moved | "
          "redesign conclusions |")
    print("|---|---|---:|---:|---|---:|---:|---:|---|")
    for name, path in runs:
        b, vb = read_claims(path), read_verdicts(path)
        d = diff_claims(a, b)
        vd = diff_verdicts(va, vb)
        counts = b["status"].value_counts()
        c = " / ".join(str(int(counts.get(s, 0))) for s in
                       ("reproduced", "close", "discrepant", "contradicted", "not-determinable"))
        arch, threads = _kernel(path)
        same = "same" if _redesign(path) == ref_redesign else "DIFFERENT"
        print(f"| {name} | {arch} | {threads} | {len(b)} | {c} | {d.changed} | {vd.changed} | {d.moved} | {same} |")


if __name__ == "__main__":
    main(sys.argv[1:])
