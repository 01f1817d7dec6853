"""The guarded Snakemake run behind ``replicate run``: checks before it starts and signal
forwarding while it runs.

Before a run: the registry is valid (:func:`check_registry`), no live or stale Snakemake
lock holds the folder (:func:`check_lock`), and damaged workflow outputs (tables, figures,
the report) are removed so they are rebuilt (:func:`rebuild_damaged`). During it: :func:`run_forwarding_signals`.
"""

import os
import subprocess
import sys
from pathlib import Path

from .errors import ConfigError


def check_registry(path=None):
    """Validate the registry before anything runs: its format (one line naming the entry and its
    line), and that every compared entry names a stage that exists and a quantity it writes."""
    from .claims.registry import load_registry
    from .stages import AVAILABLE, QUANTITIES
    for e in load_registry(path):
        if e.is_input:
            continue
        if e.stage not in AVAILABLE:
            raise ConfigError(f"registry entry {e.id!r} (line {e.line}): stage: expected one of "
                              f"{', '.join(AVAILABLE)}, got {e.stage!r}")
        q = e.replicated.get("quantity")
        if q not in QUANTITIES[e.stage]:
            raise ConfigError(f"registry entry {e.id!r} (line {e.line}): replicated.quantity: expected one of "
                              f"stage {e.stage!r}'s {', '.join(sorted(QUANTITIES[e.stage]))}, got {q!r}")


def _is_snakemake(cmd):
    """Whether a command line runs Snakemake itself: ``snakemake ...``, ``python -m snakemake ...``
    or ``python .../snakemake/__main__.py ...`` (not a job script, an editor or ``tail`` of its log)."""
    if not cmd:
        return False
    if Path(cmd[0]).name == "snakemake":
        return True
    if not Path(cmd[0]).name.startswith("python"):
        return False
    if any(cmd[i] == "-m" and cmd[i + 1] == "snakemake" for i in range(len(cmd) - 1)):
        return True
    return len(cmd) > 1 and Path(cmd[1]).parts[-2:] == ("snakemake", "__main__.py")


def _snakemake_directory(cmd, cwd):
    """The working directory a Snakemake command line works in (``--directory``/``-d``, else its cwd)."""
    for i, c in enumerate(cmd):
        if c in ("--directory", "-d") and i + 1 < len(cmd):
            d = cmd[i + 1]
        elif c.startswith("--directory="):
            d = c.split("=", 1)[1]
        elif c.startswith("-d") and len(c) > 2 and not c.startswith("--"):
            d = c[2:]
        else:
            continue
        return (Path(cwd) / d).resolve() if cwd else Path(d).resolve()
    return Path(cwd).resolve() if cwd else None


def _snakemake_processes(workdir):
    """Live Snakemake processes on this machine working in ``workdir`` (pid list). Runs on other
    machines sharing the folder cannot be seen."""
    import psutil
    target = Path(workdir).resolve()
    pids = []
    for proc in psutil.process_iter(["pid", "cmdline", "cwd"]):
        try:
            cmd = proc.info["cmdline"] or []
            if proc.info["pid"] == os.getpid() or not _is_snakemake(cmd):
                continue
            if _snakemake_directory(cmd, proc.info["cwd"]) == target:
                pids.append(proc.info["pid"])
        except (psutil.Error, OSError):
            continue
    return pids


def check_lock(workdir):
    """Refuse to start while Snakemake's lock is held: by a live run (wait for it) or by a run
    that was killed (stale: say how to clear it safely)."""
    locks = list((Path(workdir) / ".snakemake" / "locks").glob("*.lock"))
    if not locks:
        return
    live = _snakemake_processes(workdir)
    if live:
        raise ConfigError(f"another run is working in {workdir} (Snakemake pid {', '.join(map(str, live))}); "
                          "wait for it to finish or stop it with Ctrl-C")
    raise ConfigError(f"a killed run left a stale lock in {Path(workdir) / '.snakemake' / 'locks'} and no "
                      "Snakemake process on this machine works here; unless a run on another machine uses this "
                      "folder, clear it with `replicate -- --unlock`, then rerun")


def workflow_outputs(base):
    """Glob patterns of the outputs the workflow writes with a manifest, read from the rules' paths.

    Parameters
    ----------
    base : str or Path
        The folder holding the workflow (``workflow/rules/*.smk``).

    Returns
    -------
    list of str
        Sorted patterns relative to the working directory: tables (``results/...csv``, ``.json``),
        figures (``figures/...png``, ``.svg``) and the report (``report/...html``); a wildcard
        such as ``{chunk}`` becomes ``*``. Logs and benchmarks (no manifest) are not among them.
    """
    import re
    patterns = set()
    for smk in sorted((Path(base) / "workflow" / "rules").glob("*.smk")):
        for path in re.findall(r'"((?:results|figures|report)/[^"]+\.(?:csv|json|png|svg|html))"', smk.read_text()):
            patterns.add(re.sub(r"\{[^}]+\}", "*", path))
    return sorted(patterns)


def rebuild_damaged(workdir, base, dry_run=False):
    """Remove every workflow output that no longer matches its manifest, so that the run rebuilds it.

    Tables under ``results/``, figures under ``figures/`` and the report under ``report/``
    (:func:`workflow_outputs`) truncated, overwritten or left without their manifest are
    removed with their manifest, each with one line on stderr naming it; Snakemake then
    rebuilds them and what depends on them, so a damaged output is never served. Files the
    workflow does not write are left alone.

    Parameters
    ----------
    workdir : str or Path
        The working directory of the run.
    base : str or Path
        The folder holding the workflow.
    dry_run : bool
        Only name the damaged outputs (``replicate -n``); nothing is removed.

    Returns
    -------
    list of pathlib.Path
        The damaged outputs (removed unless ``dry_run``).
    """
    from .manifests import damaged_outputs, remove_output
    damaged = damaged_outputs(workdir, workflow_outputs(base))
    for path, why in damaged:
        rel = path.relative_to(workdir).as_posix()
        if dry_run:
            print(f"replicate: {rel}: {why}; a real run rebuilds it", file=sys.stderr)
        else:
            remove_output(path)
            print(f"replicate: {rel}: {why}; removed, the run rebuilds it", file=sys.stderr)
    return [path for path, _ in damaged]


def _die_with_parent():
    """In the child: receive SIGTERM when the wrapper dies (Linux), so Snakemake never outlives it;
    and the forwarded signals at their default disposition. A process started in the background
    by a shell without job control inherits SIGINT and SIGQUIT ignored, and so would Snakemake,
    which then ran to the end after a forwarded Ctrl-C."""
    import ctypes
    import signal
    for name in FORWARDED:
        signal.signal(getattr(signal, name), signal.SIG_DFL)
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)   # PR_SET_PDEATHSIG
    except OSError:
        pass


FORWARDED = ("SIGINT", "SIGTERM", "SIGHUP", "SIGQUIT")


def run_forwarding_signals(cmd):
    """Run ``cmd`` in its own process group and forward SIGINT, SIGTERM, SIGHUP and SIGQUIT to
    it, so that Snakemake shuts down by itself (releasing its lock, marking incomplete jobs)
    instead of being killed; if the wrapper itself is killed, Snakemake gets SIGTERM."""
    import signal
    proc = subprocess.Popen(cmd, process_group=0, preexec_fn=_die_with_parent)  # Ctrl-C reaches the wrapper only

    def forward(signum, frame):
        try:
            os.killpg(proc.pid, signal.SIGINT if signum == signal.SIGQUIT else signum)
        except ProcessLookupError:
            pass

    previous = {getattr(signal, s): signal.signal(getattr(signal, s), forward) for s in FORWARDED}
    try:
        while True:
            try:
                return proc.wait()
            except InterruptedError:
                continue
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
