"""Faults: a crash mid-write leaves no partial table; an interrupted run resumes to the same results."""

import signal
import subprocess
import sys
import time

import pandas as pd
import pytest

from replication.tables import write_table



class Boom(RuntimeError):
    pass


def test_crash_mid_write_leaves_no_partial_table(tmp_path, monkeypatch):
    target = tmp_path / "results" / "t.csv"
    write_table(pd.DataFrame({"a": [1, 2]}), target)
    before = target.read_text()

    def exploding(self, fh, **kw):
        fh.write("a\n1\n")                      # half a table reaches the temporary file ...
        raise Boom("disk full")                 # ... then the stage dies

    monkeypatch.setattr(pd.DataFrame, "to_csv", exploding)
    with pytest.raises(Boom):
        write_table(pd.DataFrame({"a": [3, 4, 5]}), target)
    assert target.read_text() == before                      # the old table is intact
    assert [p.name for p in target.parent.iterdir()] == ["t.csv"]   # no temporary left behind


@pytest.mark.slow
def test_interrupted_run_resumes_to_the_same_results(tmp_path, fast_run):
    """SIGINT part-way through a run, then run again: the claims equal an uninterrupted run's."""
    ref_dir, cfg, _, _, ref = fast_run
    assert ref.returncode == 0
    cmd = [sys.executable, "-m", "replication.cli", "--configfile", str(cfg), "--cores", "2"]
    proc = subprocess.Popen(cmd, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    deadline = time.time() + 120
    while time.time() < deadline and not (tmp_path / "results" / "plants" / "quantities.csv").exists():
        time.sleep(0.2)
    import os
    os.killpg(proc.pid, signal.SIGINT)                       # like Ctrl-C in a terminal
    proc.wait(timeout=120)
    assert not (tmp_path / "report" / "index.html").exists()  # it really was interrupted
    resumed = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=1200)
    assert resumed.returncode == 0, resumed.stdout[-2000:] + resumed.stderr[-2000:]
    keep = ["id", "reading", "status", "replicated"]
    a = pd.read_csv(ref_dir / "results" / "claims.csv", keep_default_na=False)[keep]
    b = pd.read_csv(tmp_path / "results" / "claims.csv", keep_default_na=False)[keep]
    pd.testing.assert_frame_equal(a.reset_index(drop=True), b.reset_index(drop=True))
