"""Faults: a crash mid-write leaves no partial table; an interrupted run resumes to the same results."""

import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from replication.tables import write_table

REPO = Path(__file__).resolve().parent.parent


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
    assert target.read_text() == before                      # the old table is intact ...
    assert sorted(p.name for p in target.parent.iterdir()) == [".t.csv.manifest.json", "t.csv"]  # no temporary
    from replication.tables import read_table
    assert read_table(target)["a"].tolist() == [1, 2]        # ... and still matches its manifest


def _start_then_wait_for(cmd, cwd, table, **popen):
    """Start a run in its own session and wait until ``table`` (under results/) is written."""
    proc = subprocess.Popen(cmd, cwd=cwd, start_new_session=True, **popen)
    deadline = time.time() + 120
    while time.time() < deadline and not (cwd / "results" / table).exists():
        time.sleep(0.2)
    return proc


@pytest.mark.slow
def test_interrupted_then_killed_run_resumes_to_the_same_results(tmp_path, fast_run):
    """Ctrl-C part-way through a run (SIGINT to its process group, as a terminal sends it): the
    lock is released and the run stops. The next run is killed (SIGKILL to every process): then
    `replicate` says the lock is stale and how to clear it (exit 2, one line). After
    `replicate -- --unlock` a plain rerun resumes and gives the uninterrupted run's claims."""
    import os
    import psutil
    ref_dir, cfg, _, _, ref = fast_run
    assert ref.returncode == 0
    cmd = [sys.executable, "-m", "replication.cli", "--configfile", str(cfg), "--cores", "2"]
    locks = tmp_path / ".snakemake" / "locks"

    proc = _start_then_wait_for(cmd, tmp_path, "plants/quantities.csv", stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True)
    os.killpg(proc.pid, signal.SIGINT)                       # like Ctrl-C in a terminal
    try:
        out, _ = proc.communicate(timeout=120)               # read the output while waiting: never a full pipe
    except subprocess.TimeoutExpired:
        proc.kill()
        out, _ = proc.communicate()
        pytest.fail(f"the interrupted run did not stop within 120 s; its output ends:\n{out[-4000:]}")
    assert proc.returncode != 0 and not (tmp_path / "report" / "index.html").exists()   # really interrupted
    assert not list(locks.glob("*.lock"))                   # Snakemake shut down by itself

    proc = _start_then_wait_for(cmd, tmp_path, "uncertainty/quantities.csv", stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)
    victims = [proc.pid] + [c.pid for c in psutil.Process(proc.pid).children(recursive=True)]
    for pid in victims:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    proc.wait(timeout=60)
    psutil.wait_procs([psutil.Process(p) for p in victims if psutil.pid_exists(p)], timeout=30)
    assert list(locks.glob("*.lock")), "the kill left no lock to detect"
    again = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    lines = [line for line in again.stderr.splitlines() if line.strip()]
    assert again.returncode == 2 and len(lines) == 1 and "stale lock" in lines[0] and "--unlock" in lines[0], \
        again.stderr
    unlock = subprocess.run(cmd + ["--", "--unlock"], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert unlock.returncode == 0, unlock.stderr[-2000:]
    resumed = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=1200)
    assert resumed.returncode == 0, resumed.stdout[-2000:] + resumed.stderr[-2000:]
    pd.testing.assert_frame_equal(_claims(tmp_path), _claims(ref_dir))


def test_registry_errors_are_found_before_anything_runs(tmp_path):
    """An unknown stage (a typo) is an error naming the entry and its line, not a silent `pending`."""
    from replication.claims.registry import REGISTRY_PATH
    from replication.runner import check_registry
    from replication.errors import ConfigError
    text = REGISTRY_PATH.read_text(encoding="utf-8")
    assert "stage: modal\n" in text
    bad = tmp_path / "registry.yaml"
    bad.write_text(text.replace("stage: modal\n", "stage: modall\n", 1), encoding="utf-8")
    line = text[:text.index("stage: modal\n")].count("\n") + 1
    with pytest.raises(ConfigError, match=r"stage: expected one of .*got 'modall'") as exc:
        check_registry(bad)
    entry_line = int(str(exc.value).split("(line ")[1].split(")")[0])
    assert entry_line < line                                    # the entry's first line, above its stage field
    check_registry(REGISTRY_PATH)                               # the package registry passes
    bad.write_text(text.replace("quantity: lambda_root", "quantity: lambda_rot", 1), encoding="utf-8")
    with pytest.raises(ConfigError, match=r"replicated.quantity: expected one of .*got 'lambda_rot'"):
        check_registry(bad)


def _age_code(work, when):
    """Date the copied code before the copied results, so only what a test changes is newer."""
    import os
    for name in ("Snakefile", "workflow", "replication"):
        root = work / name
        for f in ([root] if root.is_file() else [f for f in root.rglob("*") if f.is_file()]):
            os.utime(f, (when, when))


def _claims(path):
    keep = ["id", "reading", "status", "replicated"]
    return pd.read_csv(path / "results" / "claims.csv", keep_default_na=False)[keep].reset_index(drop=True)


def _idle_copy(tmp_path, fast_run):
    """A copy of the finished fast run in ``tmp_path / "work"`` on which a dry run has nothing to do:
    (the run's folder, its configuration, its claims, the copy)."""
    ref_dir, cfg, _, _, ref = fast_run
    assert ref.returncode == 0
    work = tmp_path / "work"
    _copy_run(ref_dir, work)
    nothing = _replicate_in(work, cfg, "-n")
    assert nothing.returncode == 0 and "Nothing to be done" in nothing.stdout + nothing.stderr, nothing.stdout[-3000:]
    return ref_dir, cfg, _claims(ref_dir), work


def _copy_run(ref_dir, work):
    import shutil
    shutil.copytree(ref_dir, work, copy_function=shutil.copy2, symlinks=True)


def _replicate_in(work, cfg, *extra):
    return subprocess.run([sys.executable, "-m", "replication.cli", "--configfile", str(cfg), "--cores", "2", *extra],
                          cwd=work, capture_output=True, text=True, timeout=1200)


@pytest.mark.slow
def test_damaged_and_deleted_tables_are_rebuilt_never_served(tmp_path, fast_run):
    """On a copy of a finished fast run: an equivalent configuration reruns nothing; a table
    truncated at a line boundary, one overwritten with garbage and one deleted are each rebuilt
    by the next `replicate`, which ends with exactly the clean run's claims."""
    import yaml
    ref_dir, cfg, reference, work = _idle_copy(tmp_path, fast_run)

    raw = yaml.safe_load(Path(cfg).read_text())                 # equivalent, keys reordered
    reordered = tmp_path / "reordered.yaml"
    reordered.write_text(yaml.safe_dump({k: (dict(reversed(list(v.items()))) if isinstance(v, dict) else v)
                                         for k, v in reversed(list(raw.items()))}, sort_keys=False))
    same = _replicate_in(work, reordered, "-n")
    assert "Nothing to be done" in same.stdout + same.stderr, same.stdout[-3000:]

    table = work / "results" / "controllers" / "quantities.csv"
    lines = table.read_text().splitlines(keepends=True)
    assert len(lines) > 4
    table.write_text("".join(lines[: len(lines) // 2]))                                 # truncated at a line
    r = _replicate_in(work, cfg)
    assert r.returncode == 0 and "results/controllers/quantities.csv" in r.stderr, r.stderr[-3000:]
    pd.testing.assert_frame_equal(_claims(work), reference)

    (work / "results" / "mu" / "quantities.csv").write_bytes(b"\x00\xff")              # garbage
    r = _replicate_in(work, cfg)
    assert r.returncode == 0 and "results/mu/quantities.csv" in r.stderr, r.stderr[-3000:]
    pd.testing.assert_frame_equal(_claims(work), reference)

    (work / "results" / "uncertainty" / "envelope.csv").unlink()                         # deleted
    r = _replicate_in(work, cfg)
    assert r.returncode == 0 and (work / "results" / "uncertainty" / "envelope.csv").is_file()
    pd.testing.assert_frame_equal(_claims(work), reference)
    assert not any(p.name.endswith(".tmp") for p in (work / "results").rglob("*"))


@pytest.mark.slow
def test_damaged_figures_and_report_are_rebuilt_never_served(tmp_path, fast_run):
    """On a copy of a finished fast run: nothing to do; a figure truncated and the report edited
    are each found by the next `replicate` (one line naming it), rebuilt, and match their manifests
    again; the figure is byte-identical to the clean run's and the claims are unchanged."""
    from replication.manifests import file_problem
    ref_dir, cfg, reference, work = _idle_copy(tmp_path, fast_run)

    figure = work / "figures" / "fig10.png"
    data = figure.read_bytes()
    assert len(data) > 1000 and file_problem(figure) is None
    figure.write_bytes(data[: len(data) // 2])                                          # truncated PNG
    r = _replicate_in(work, cfg)
    assert r.returncode == 0 and "figures/fig10.png" in r.stderr, r.stderr[-3000:]
    assert file_problem(figure) is None and figure.read_bytes() == (ref_dir / "figures" / "fig10.png").read_bytes()
    assert file_problem(work / "report" / "index.html") is None
    pd.testing.assert_frame_equal(_claims(work), reference)

    report = work / "report" / "index.html"
    report.write_text(report.read_text(encoding="utf-8").replace("Replication report", "Edited", 1),
                      encoding="utf-8")                                                 # edited report
    r = _replicate_in(work, cfg)
    assert r.returncode == 0 and "report/index.html" in r.stderr, r.stderr[-3000:]
    assert file_problem(report) is None and "Edited" not in report.read_text(encoding="utf-8")
    pd.testing.assert_frame_equal(_claims(work), reference)
    assert not any(p.name.endswith(".tmp") for d in ("figures", "report") for p in (work / d).rglob("*"))


@pytest.mark.slow
def test_a_failed_stage_fails_every_run_until_it_succeeds(tmp_path, fast_run):
    """A copy of the workflow whose rootlocus script raises: the run exits 1 and so does the next
    (its outputs are gone, and every output is a target); once fixed, the claims are the clean
    run's. (Modification times only: the copied workflow has other paths than the run's.)"""
    import shutil
    ref_dir, cfg, _, _, ref = fast_run
    assert ref.returncode == 0
    work = tmp_path / "work"
    _copy_run(ref_dir, work)
    for name in ("Snakefile", "workflow", "replication"):
        src = REPO / name
        (shutil.copytree(src, work / name, copy_function=shutil.copy2, ignore=shutil.ignore_patterns("__pycache__"))
         if src.is_dir() else shutil.copy2(src, work / name))
    _age_code(work, (work / "results" / "claims.csv").stat().st_mtime - 3600)
    run = lambda: _replicate_in(work, cfg, "--", "--rerun-triggers", "mtime")
    script = work / "workflow" / "scripts" / "rootlocus.py"
    original = script.read_text()
    script.write_text('raise RuntimeError("injected failure")\n' + original)
    failed = run()
    assert failed.returncode == 1 and "injected failure" in failed.stdout + failed.stderr
    assert not (work / "results" / "rootlocus" / "quantities.csv").exists()          # Snakemake removed it
    assert run().returncode == 1                                                     # still failing: never 0
    script.write_text(original)
    fixed = run()
    assert fixed.returncode == 0, fixed.stderr[-3000:]
    pd.testing.assert_frame_equal(_claims(work), _claims(ref_dir))


def test_forwarded_signals_are_not_ignored_by_snakemake_when_the_wrapper_inherited_them_ignored():
    """A shell without job control starts a background command with SIGINT ignored; `replicate`
    installs its own forwarding handler, but Snakemake inherited the ignored disposition and ran to
    the end after a forwarded Ctrl-C. The child must start with SIGINT at its default, where Python
    installs KeyboardInterrupt."""
    from replication.runner import run_forwarding_signals
    code = ("import signal, sys; "
            "sys.exit(0 if signal.getsignal(signal.SIGINT) is signal.default_int_handler else 3)")
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        assert run_forwarding_signals([sys.executable, "-c", code]) == 0
    finally:
        signal.signal(signal.SIGINT, previous)
