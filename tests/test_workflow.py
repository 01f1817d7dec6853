"""The workflow end to end in a temporary directory, and bad input at the command line."""

import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from replication.claims.readings import ALL_AXES
from replication.claims.registry import load_registry
from replication.stages import AVAILABLE

REPO = Path(__file__).resolve().parent.parent
FAST = REPO / "config" / "fast.yaml"


def _rule_inputs(text):
    """Rule name -> its ``input:`` line, from Snakemake's dry-run listing."""
    out, rule = {}, None
    for line in text.splitlines():
        m = re.match(r"^(?:local)?rule (\w+):", line.strip())
        if m:
            rule = m.group(1)
        elif rule and line.strip().startswith("input:"):
            out[rule] = line
    return out


def replicate(cwd, *args):
    return subprocess.run([sys.executable, "-m", "replication.cli", *args], cwd=cwd,
                          capture_output=True, text=True, timeout=900)


@pytest.mark.parametrize("override, key", [
    ("model.payload_mass=-0.25", "model.payload_mass"),
    ("model.uncertainty_box=1.0", "model.uncertainty_box"),
    ("readings.lambdas=[rounded]", "readings.lambdas"),
])
def test_bad_input_exits_nonzero_with_one_line_and_no_output(tmp_path, override, key):
    r = replicate(tmp_path, "--configfile", str(FAST), "--config", override)
    assert r.returncode == 2
    lines = [l for l in r.stderr.splitlines() if l.strip()]
    assert len(lines) == 1 and key in lines[0], r.stderr
    assert list(tmp_path.iterdir()) == []


def test_unknown_config_file(tmp_path):
    r = replicate(tmp_path, "--configfile", str(tmp_path / "nope.yaml"))
    assert r.returncode == 2 and "nope.yaml" in r.stderr
    assert list(tmp_path.iterdir()) == []


def test_help():
    r = replicate(REPO, "--help")
    assert r.returncode == 0 and "replicate" in r.stdout


@pytest.mark.slow
def test_workflow_end_to_end(fast_run):
    tmp_path, cfg, dry, results_after_dry_run, run = fast_run
    assert dry.returncode == 0, dry.stderr[-2000:]
    text = dry.stdout + dry.stderr
    for rule in ("modal", "plants", "uncertainty", "claims", "report"):
        assert f"rule {rule}:" in text
    assert not results_after_dry_run
    # Each rule lists the package modules it uses, and not those of other stages.
    inputs = _rule_inputs(text)
    assert "replication/model/modal.py" in inputs["modal"] and "replication/model/uncertainty.py" not in inputs["modal"]
    assert "replication/stages/uncertainty.py" in inputs["uncertainty"]
    assert "replication/claims/compare.py" in inputs["claims"]
    assert "replication/report/templates/report.html.j2" in inputs["report"]

    assert run.returncode == 0, run.stderr[-3000:]
    assert "Report:" in run.stdout
    html = (tmp_path / "report" / "index.html").read_text()
    claims = pd.read_csv(tmp_path / "results" / "claims.csv", dtype={a: str for a in ALL_AXES},
                         keep_default_na=False)
    registry = load_registry()
    compared = {e.id: e for e in registry if not e.is_input}
    assert set(claims["id"]) == set(compared)
    for e in registry:
        assert e.id in html
    # the scoreboard's literal counts add up to one row per compared claim
    counts = dict(re.findall(r'data-count="([a-z-]+)">(\d+)<', html))
    assert sum(int(v) for v in counts.values()) == len(compared)
    assert html.count('class="claim-row"') == len(compared)
    # pending only where the stage belongs to a later issue
    for _, row in claims.iterrows():
        e = compared[row["id"]]
        if row["status"] == "pending":
            assert e.stage not in AVAILABLE, row["id"]
        else:
            assert e.stage in AVAILABLE or e.published is None, row["id"]
    # the readings of config/fast.yaml: two lambda options give two rows for Eq. 31
    assert set(claims.loc[claims["id"] == "eq31.beta1", "lambdas"]) == {"printed", "exact"}
    for stem in ("fig06", "fig06_envelope", "fig07", "fig08", "fig09", "fig10", "fig11", "fig12", "fig13", "fig14", "fig15",
                 "fig16", "fig17", "fig18"):
        for ext in ("png", "svg"):
            assert (tmp_path / "figures" / f"{stem}.{ext}").stat().st_size > 1000

    # the Monte Carlo scattered into the configured chunks and was gathered
    assert sorted(p.name for p in (tmp_path / "results" / "montecarlo").glob("chunk_*.csv")) == \
        ["chunk_0.csv", "chunk_1.csv"]
    summary = pd.read_csv(tmp_path / "results" / "montecarlo" / "summary.csv")
    assert set(summary["controller"]) >= {"eq40", "eq44"} and (summary["n"] == 8).all()

    again = replicate(tmp_path, "--configfile", str(cfg), "-n", "--cores", "2")
    assert again.returncode == 0
    assert "Nothing to be done" in again.stdout + again.stderr

    # A changed choice reruns its stage and what depends on it, not the upstream ones.
    changed = replicate(tmp_path, "--configfile", str(cfg), "--config", "weights.W_u=2.0", "-n",
                        "--cores", "2")
    out = changed.stdout + changed.stderr
    assert "rule uncertainty:" in out and "rule claims:" in out
    assert "rule modal:" not in out and "rule plants:" not in out
