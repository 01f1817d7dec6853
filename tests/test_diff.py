"""replicate diff: matching, worse/better detection, formats, exit codes, baseline."""

import json
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from replication.claims.diff import (BASELINE_COLUMNS, diff_claims, paper_side, read_claims, render,
                                     value_moved, write_baseline)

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
    assert r.worse == 2 and r.changed == 4
    assert r.exit_code("worse") == 1 and r.exit_code("any") == 1
    same = diff_claims(A, A)
    assert same.exit_code() == 0 and same.changed == 0 and same.moved == 0


def test_a_better_status_fails_the_strict_gate_but_not_fail_on_worse():
    B = A.copy()
    B.loc[1, ["replicated", "status"]] = ["0.5", "reproduced"]      # contradicted -> reproduced
    r = diff_claims(A, B)
    assert r.worse == 0 and r.changed == 1
    assert r.exit_code("any") == 1 and r.exit_code("worse") == 0


@pytest.mark.parametrize("published, rule, a, b, moved", [
    # digits claims move at half a unit of the last printed digit (1.15: 0.005)
    ("1.15", "digits", "1.1487", "1.1490", False),
    ("1.15", "digits", "1.1487", "1.1536", False),      # 0.0049 < 0.005
    ("1.15", "digits", "1.1487", "1.1537", True),       # 0.0050
    ("104.1", "digits", "104.078", "104.131", True),    # 0.053 >= 0.05
    ("104.1", "digits", "104.078", "104.120", False),
    # values without printed digits: relative tolerance 1e-3
    ("1", "at_most", "5.96e+04", "5.964e+04", False),    # 6.7e-4
    ("1", "at_most", "5.96e+04", "5.97e+04", True),      # 1.7e-3
    ("210 × 10^9", "digits", "2.1e11", "2.1001e11", False),
    ("not given", None, "0.297542", "0.297900", True),
    ("1", "at_most", "inf", "inf", False),
    ("1", "at_most", "inf", "1e300", True),
    ("holds", "holds", "holds", "fails", True),
    ("stable", "category", "stable", "stable", False),
    # intervals (a robstab margin): each end by the same rule
    ("5", "digits", "[0.002797, 1.336]", "[0.002801, 1.341]", False),    # both ends within 0.5
    ("5", "digits", "[0.002797, 1.336]", "[0.002797, 1.9]", True),       # the upper end moved 0.56
    ("1", "below", "[0.4, 1.2]", "[0.4, 1.2003]", False),               # 2.5e-4 < 1e-3
    ("5", "digits", "[0.75, unbounded)", "[0.75, unbounded)", False),
    ("5", "digits", "[0.75, unbounded)", "[0.75, 1.98]", True),
    ("5", "digits", "[0.75, 1.98]", "0.75", True),                       # interval -> point: text changed
])
def test_value_moved_rule(published, rule, a, b, moved):
    assert value_moved(a, b, published, rule) is moved
    assert value_moved(b, a, published, rule) is moved           # symmetric


def test_a_moved_value_with_the_same_status_fails_the_strict_gate():
    B = A.copy()
    B.loc[1, "replicated"] = "3.3"                                # contradicted either way; 3.2 -> 3.3
    r = diff_claims(A, B, registry=[])                            # rule unknown: relative tolerance
    assert r.changed == 0 and r.moved == 1 and "(moved)" in r.table.loc[1, "status"]
    assert r.exit_code() == 1 and r.exit_code("worse") == 0
    assert diff_claims(A, B, rtol=0.05, registry=[]).exit_code() == 0   # 3 % is inside 5 %


def test_formats():
    r = diff_claims(A, A)
    assert render(r, "md").startswith("| id | location | reading | A | B | change | status |")
    assert json.loads(render(r, "json"))["worse"] == 0
    assert "0 worse, 0 changed status, 0 moved value" in render(r, "text")
    with pytest.raises(ValueError, match="format"):
        render(r, "html")


def test_paper_side_lists_every_claim_and_never_fails():
    p = paper_side()
    assert len(p) >= 40 and (p["status"] == "published").all()
    r = diff_claims(p, A)
    assert r.exit_code() == 0 and len(r.table) == len(A)


def test_baseline_round_trip(tmp_path):
    write_baseline(A, tmp_path / "b.json")
    back = read_claims(tmp_path / "b.json")
    assert diff_claims(back, A).changed == 0 and diff_claims(back, A).moved == 0
    with pytest.raises(FileNotFoundError):
        read_claims(tmp_path / "nothing")


def _diff(cwd, *args):
    return subprocess.run([sys.executable, "-m", "replication.cli", "diff", *args], cwd=cwd,
                          capture_output=True, text=True, timeout=1200)


def _one_line(stderr):
    lines = [line for line in stderr.splitlines() if line.strip()]
    assert len(lines) == 1, stderr
    return lines[0]


def test_cli_exit_codes(tmp_path):
    write_baseline(A, tmp_path / "a.json")
    B = A.copy()
    B.loc[0, "status"] = "discrepant"
    write_baseline(B, tmp_path / "b.json")
    C = A.copy()
    C.loc[1, ["replicated", "status"]] = ["0.5", "reproduced"]
    write_baseline(C, tmp_path / "c.json")
    assert _diff(tmp_path, "a.json", "a.json").returncode == 0
    worse = _diff(tmp_path, "a.json", "b.json", "--format", "md")
    assert worse.returncode == 1 and "(worse)" in worse.stdout
    better = _diff(tmp_path, "a.json", "c.json")
    assert better.returncode == 1 and "(better)" in better.stdout
    assert _diff(tmp_path, "a.json", "c.json", "--fail-on", "worse").returncode == 0
    assert _diff(tmp_path, "a.json", "b.json", "--fail-on", "worse").returncode == 1
    js = _diff(tmp_path, "a.json", "b.json", "--format", "json")
    assert json.loads(js.stdout)["worse"] == 1


def test_one_side_is_compared_with_the_current_results(tmp_path):
    """`replicate diff X` is the gate X against ./results (whose claims.csv must match its
    manifest); `replicate diff` and `replicate diff paper` list ./results beside the paper."""
    from replication.tables import write_table
    write_baseline(A, tmp_path / "a.json")
    B = A.copy()
    B.loc[1, ["replicated", "status"]] = ["0.5", "reproduced"]
    write_table(B, tmp_path / "results" / "claims.csv")
    moved = _diff(tmp_path, "a.json")
    assert moved.returncode == 1 and "(better)" in moved.stdout
    write_table(A, tmp_path / "results" / "claims.csv")
    assert _diff(tmp_path, "a.json").returncode == 0
    for args in ((), ("paper",)):
        listing = _diff(tmp_path, *args)
        assert listing.returncode == 0 and "published -> reproduced" in listing.stdout
    (tmp_path / "results" / ".claims.csv.manifest.json").unlink()      # ./results must be verifiable
    bad = _diff(tmp_path, "a.json")
    assert bad.returncode == 2 and "manifest" in _one_line(bad.stderr)


@pytest.mark.parametrize("args, needle", [
    (("a.json", "b.json", "--format", "html"), "--format"),
    (("a.json", "missing.json"), "missing.json"),
    (("a.json", "broken.json"), "broken.json"),
    (("a.json", "no-such-revision-xyz"), "no-such-revision-xyz"),
    (("paper", "paper"), "paper"),
    (("a.json", "paper"), "paper"),
    (("a.json", "empty.csv"), "no claims"),
    (("a.json", "dup.json"), "repeats"),
    (("a.json", "notjson.json"), "notjson.json"),
    (("a.json", "a.json", "a.json"), "at most two"),
    (("a.json", "a.json", "--fail-on", "better"), "--fail-on"),
    (("--baseline", "a.json"), "--baseline"),
    (("a.json", "a.json", "--bogus"), "--bogus"),
])
def test_cli_bad_input_exits_2_with_one_line(tmp_path, args, needle):
    write_baseline(A, tmp_path / "a.json")
    write_baseline(A, tmp_path / "b.json")
    (tmp_path / "broken.json").write_text('[{"id": "x.a", ')
    (tmp_path / "notjson.json").write_text('{"id": "x.a"}')
    (tmp_path / "empty.csv").write_text(",".join(BASELINE_COLUMNS) + "\n")
    write_baseline(pd.concat([A, A.assign(status="contradicted", replicated="99")]), tmp_path / "dup.json")
    r = _diff(tmp_path, *args)
    assert r.returncode == 2, (r.stdout, r.stderr)
    assert needle in _one_line(r.stderr) and r.stdout == ""


@pytest.mark.slow
def test_diff_against_a_git_revision_builds_it_in_a_worktree(fast_run):
    """`replicate diff HEAD X` builds HEAD in a temporary worktree (fast configuration): against
    the claims of a run of the same code with one row altered, exactly that row moved (exit 1);
    the build output never reaches stdout."""
    tmp, cfg, _, _, run = fast_run
    assert run.returncode == 0
    dirty = subprocess.run(["git", "-C", str(REPO), "status", "--porcelain", "--", "replication", "workflow",
                            "Snakefile", "config"], capture_output=True, text=True)
    if dirty.returncode != 0:
        pytest.skip("not a git checkout")
    if dirty.stdout.strip():
        pytest.skip("uncommitted changes in the workflow or package: HEAD is not the code under test")
    worktrees = subprocess.run(["git", "-C", str(REPO), "worktree", "list"], capture_output=True, text=True).stdout
    # a copy of the run's claims with one row moved: the build of HEAD must differ there and only there
    claims = read_claims(tmp / "results")
    k = int(claims.index[claims["status"] == "reproduced"][0])
    moved = claims.copy()
    moved.loc[k, "status"] = "contradicted"
    write_baseline(moved, tmp / "moved.json")
    d = _diff(tmp, "HEAD", str(tmp / "moved.json"), "--configfile", str(cfg), "--format", "json")
    assert d.returncode == 1, d.stdout[-3000:] + d.stderr[-2000:]
    out = json.loads(d.stdout)                                   # valid JSON: the build log went elsewhere
    assert out["changed"] == 1 and out["moved"] == 0 and len(out["rows"]) == len(claims)
    changed = [r for r in out["rows"] if "(" in r["status"]]
    assert [(r["id"], r["reading"]) for r in changed] == [(claims.loc[k, "id"], claims.loc[k, "reading"])]
    assert "built HEAD" in d.stderr
    after = subprocess.run(["git", "-C", str(REPO), "worktree", "list"], capture_output=True, text=True).stdout
    assert after == worktrees                                    # the temporary worktree is gone


# The full configuration from scratch against the committed baseline (tests/baseline/claims.json) is
# a CI gate, not a test: .ci/steps/50-replicate.sh and 60-diff-baseline.sh.


def test_a_revision_that_fails_to_build_is_one_line_with_exit_2(tmp_path):
    """`replicate diff HEAD` whose build fails (here: a configuration the revision rejects) exits 2
    with one line naming the revision and the kept log, and leaves no worktree behind."""
    if subprocess.run(["git", "-C", str(REPO), "rev-parse", "HEAD"], capture_output=True).returncode != 0:
        pytest.skip("not a git checkout")
    bad = tmp_path / "bad.yaml"
    bad.write_text("model:\n  payload_mass: -1\n")
    write_baseline(A, tmp_path / "a.json")
    before = subprocess.run(["git", "-C", str(REPO), "worktree", "list"], capture_output=True, text=True).stdout
    r = _diff(tmp_path, "HEAD", "a.json", "--configfile", str(bad))
    line = _one_line(r.stderr)
    assert r.returncode == 2 and "HEAD" in line and "failed" in line and r.stdout == ""
    log = Path(line.split("its log is ")[1].strip())
    assert "payload_mass" in log.read_text()
    log.unlink()
    after = subprocess.run(["git", "-C", str(REPO), "worktree", "list"], capture_output=True, text=True).stdout
    assert after == before
