"""The Monte Carlo stage on a real SLURM cluster (tools/slurm-up.sh), equal to a local run."""

import shutil
import subprocess
import sys

import pandas as pd
import pytest

from .conftest import REPO


def _cluster_or_skip():
    try:
        import snakemake_executor_plugin_slurm  # noqa: F401
    except ImportError:
        pytest.skip("snakemake-executor-plugin-slurm is not installed (pip install -e '.[test]')")
    if not shutil.which("sinfo"):
        pytest.skip("no SLURM client on this machine (run tools/slurm-up.sh)")
    p = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True, timeout=30)
    if p.returncode != 0 or not any(s in p.stdout for s in ("idle", "mixed", "alloc")):
        pytest.skip(f"the SLURM cluster does not answer (sinfo: {p.stdout.strip() or p.stderr.strip()}); "
                    "run tools/slurm-up.sh")


@pytest.mark.slow
def test_montecarlo_through_slurm_equals_local(tmp_path, fast_run):
    _cluster_or_skip()
    local_dir, cfg, _, _, run = fast_run
    assert run.returncode == 0
    target = "results/montecarlo/summary.csv"
    p = subprocess.run([sys.executable, "-m", "replication.cli", "--configfile", str(cfg), "--workflow-profile",
                        str(REPO / "profiles" / "slurm"), target], cwd=tmp_path, capture_output=True, text=True,
                       timeout=1500)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    assert "slurm" in (p.stdout + p.stderr).lower()
    for name in ["summary.csv"] + [f.name for f in (local_dir / "results" / "montecarlo").glob("chunk_*.csv")]:
        a = pd.read_csv(local_dir / "results" / "montecarlo" / name)
        b = pd.read_csv(tmp_path / "results" / "montecarlo" / name)
        pd.testing.assert_frame_equal(a, b, check_exact=False, rtol=1e-9)
