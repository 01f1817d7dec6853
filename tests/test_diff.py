"""replicate diff: matching, worse/better detection, formats, exit codes, baseline."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from replication.claims.diff import BASELINE_COLUMNS, diff_claims, paper_side, read_claims, render, write_baseline

REPO = Path(__file__).resolve().parent.parent


def side(rows):
    return pd.DataFrame([dict(zip(BASELINE_COLUMNS, r)) for r in rows], columns=BASELINE_COLUMNS)


A = side([("x.a", "Eq. 31", "—", "1.15", "1.149", "reproduced"),
          ("x.b", "Fig. 10", "loop=literal", "1", "3.2", "contradicted"),
          ("x.c", "Fig. 7", "—", "unstable", "unstable", "reproduced")])


def test_worse_better_and_absent():
    B = side([("x.a", "Eq. 31", "—", "1.15", "1.2", "close"),                 # worse
              ("x.b", "Fig. 10", "loop=literal", "1", "0.5", "reproduced"),   # better
              ("x.d", "Sec. 4", "—", "6", "6.2", "reproduced")])              # new; x.c missing -> worse
    r = diff_claims(A, B)
    status = dict(zip(r.table["id"], r.table["status"]))
    assert status["x.a"] == "reproduced -> close (worse)"
    assert status["x.b"] == "contradicted -> reproduced (better)"
    assert status["x.c"] == "reproduced -> absent (worse)"
    assert status["x.d"].endswith("(new)")
    assert r.worse == 2 and r.exit_code == 1
    assert diff_claims(A, A).exit_code == 0 and diff_claims(A, A).changed == 0


def test_formats():
    r = diff_claims(A, A)
    assert render(r, "md").startswith("| id | location | reading | A | B | change | status |")
    assert json.loads(render(r, "json"))["worse"] == 0
    assert "0 worse, 0 changed" in render(r, "text")
    with pytest.raises(ValueError, match="format"):
        render(r, "html")


def test_paper_side_lists_every_claim_and_never_fails():
    p = paper_side()
    assert len(p) >= 40 and (p["status"] == "published").all()
    r = diff_claims(p, A)
    assert r.exit_code == 0 and len(r.table) == len(A)


def test_baseline_round_trip(tmp_path):
    write_baseline(A, tmp_path / "b.json")
    back = read_claims(tmp_path / "b.json")
    assert diff_claims(back, A).changed == 0
    with pytest.raises(FileNotFoundError):
        read_claims(tmp_path / "nothing")


def test_cli_exit_codes(tmp_path):
    write_baseline(A, tmp_path / "a.json")
    B = A.copy()
    B.loc[0, "status"] = "discrepant"
    write_baseline(B, tmp_path / "b.json")
    run = lambda *a: subprocess.run([sys.executable, "-m", "replication.cli", "diff", *a], cwd=tmp_path,
                                    capture_output=True, text=True)
    assert run("a.json", "a.json").returncode == 0
    worse = run("a.json", "b.json", "--format", "md")
    assert worse.returncode == 1 and "(worse)" in worse.stdout
    bad = run("a.json", "b.json", "--format", "html")
    assert bad.returncode == 2 and "format" in bad.stderr


@pytest.mark.slow
def test_full_replication_matches_the_committed_baseline(tmp_path):
    """The full configuration, run from scratch, changes no claim's status for the worse."""
    shutil.copytree(REPO / "config", tmp_path / "config")
    (tmp_path / "tests" / "baseline").mkdir(parents=True)
    shutil.copy(REPO / "tests" / "baseline" / "claims.json", tmp_path / "tests" / "baseline" / "claims.json")
    run = subprocess.run([sys.executable, "-m", "replication.cli", "--cores", "2"], cwd=tmp_path,
                         capture_output=True, text=True, timeout=1200)
    assert run.returncode == 0, run.stderr[-3000:]
    d = subprocess.run([sys.executable, "-m", "replication.cli", "diff", "--baseline", "--changed"], cwd=tmp_path,
                       capture_output=True, text=True)
    assert d.returncode == 0, d.stdout[-4000:]
