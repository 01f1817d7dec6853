"""The ``replicate`` command (argparse subcommands; ``replicate SUBCOMMAND --help`` for each).

    replicate [run] [--configfile FILE] [--config KEY=VALUE ...] [--cores N] [-n]
              [--workflow-profile DIR] [TARGET ...] [-- SNAKEMAKE OPTIONS]
        Validate the configuration, then run the Snakemake workflow (all cores by
        default; an interrupted run resumes: jobs Snakemake marked incomplete rerun).
        ``--config`` takes dotted keys (``model.payload_mass=0.3``). Any other
        Snakemake option goes after ``--`` (``replicate -- --forcerun mu``).
    replicate diff [A] [B] [--baseline | --update-baseline] [--fail-on any|worse]
                   [--rtol R] [--format text|md|json] [--changed] [--configfile FILE]
        Compare claims of A with those of B (default ./results). A side is a results
        directory, a claims.csv, a JSON baseline or a git revision (built in a
        temporary worktree of this repository, with --configfile if given); A may
        also be `paper` (the default when no side is given), which lists B beside the
        published values and never fails.
        --baseline compares ./results with tests/baseline/claims.json (a regression
        net, not a truth); --update-baseline rewrites it.
        Exit 0 when nothing moved, 1 when a status changed or a replicated value
        moved beyond its printed digits (--fail-on worse: only when a claim got
        worse), 2 on bad input.
    replicate report [--open]
        Print (or open) the path of report/index.html, once it matches its manifest.
    replicate figures [--baseline DIR] [--update-baseline]
        Compare figures/ with a baseline (default tests/baseline/figures/fast, the
        figures of `replicate --configfile config/fast.yaml`): hash library, then RMS;
        --update-baseline copies figures/ there and records their hashes.

Bad input exits with status 2 and one line naming the problem, before anything
is written.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

from .config import load_config, parse_yaml
from .errors import ConfigError
from .runner import check_lock, check_registry, rebuild_damaged, run_forwarding_signals

USAGE = __doc__
SUBCOMMANDS = ("run", "diff", "report", "figures")
BASELINE = Path("tests") / "baseline" / "claims.json"
FIGURE_BASELINE = Path("tests") / "baseline" / "figures" / "fast"


class UsageError(ConfigError):
    """Bad command-line usage (exit status 2, one line)."""


class _Parser(argparse.ArgumentParser):
    """argparse that raises instead of printing a usage block and exiting."""

    def error(self, message):
        raise UsageError(f"{self.prog}: {message}")


def find_workflow(start=None):
    """The directory holding the ``Snakefile``: the current directory or, for an
    editable install, the repository the package lives in."""
    for d in (Path(start or os.getcwd()), Path(__file__).resolve().parent.parent):
        if (d / "Snakefile").is_file():
            return d
    raise FileNotFoundError("replicate: no Snakefile in the current directory or beside the package")


def _key_value(text):
    if "=" not in text or text.startswith("="):
        raise argparse.ArgumentTypeError(f"expected KEY=VALUE, got {text!r}")
    key, value = text.split("=", 1)
    try:
        return key, parse_yaml(value)
    except yaml.YAMLError as exc:
        raise argparse.ArgumentTypeError(f"{key}: value {value!r} is not valid YAML "
                                         f"({str(exc).splitlines()[0]})") from None


def _cores(text):
    if text == "all":
        return text
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer or 'all', got {text!r}")
    return str(n)


def _existing_file(text):
    p = Path(text)
    if not p.is_file():
        raise argparse.ArgumentTypeError(f"expected an existing file, got {text!r}")
    return p


def run_parser():
    ap = _Parser(prog="replicate run", description="Run the replication workflow.")
    ap.add_argument("--configfile", type=_existing_file, help="config file (default config/config.yaml)")
    ap.add_argument("--config", "-C", nargs="+", type=_key_value, action="extend", default=[],
                    metavar="KEY=VALUE", help="dotted-key overrides, e.g. model.payload_mass=0.3")
    ap.add_argument("--cores", "-c", type=_cores, default="all", help="cores (default all)")
    ap.add_argument("-n", "--dry-run", action="store_true", help="show what would run")
    ap.add_argument("--workflow-profile", help="Snakemake workflow profile (e.g. profiles/slurm)")
    ap.add_argument("targets", nargs="*", metavar="TARGET",
                    help="files or rules to build (default: everything, the report included)")
    return ap


def diff_parser():
    ap = _Parser(prog="replicate diff", description="Compare claims of two sides.")
    ap.add_argument("sides", nargs="*", metavar="SIDE", help="paper, results dir, claims.csv, JSON or git revision")
    group = ap.add_mutually_exclusive_group()
    group.add_argument("--baseline", action="store_true", help="./results against tests/baseline/claims.json")
    group.add_argument("--update-baseline", action="store_true", help="rewrite tests/baseline/claims.json")
    ap.add_argument("--fail-on", choices=("any", "worse"), default="any",
                    help="exit 1 on any move (default) or only when a claim got worse")
    ap.add_argument("--rtol", type=float, default=None, help="relative tolerance for values without printed digits")
    ap.add_argument("--format", choices=("text", "md", "json"), default="text")
    ap.add_argument("--changed", action="store_true", help="only rows that changed")
    ap.add_argument("--configfile", type=_existing_file, help="config for building git revisions")
    return ap


def _split_extra(argv):
    """Arguments before ``--`` and the Snakemake options after it."""
    if "--" in argv:
        i = argv.index("--")
        return argv[:i], argv[i + 1:]
    return argv, []


def _build_revision(spec, repo, configfile):
    """Claims of git revision ``spec`` built in a temporary worktree (output to a log file)."""
    from .claims.diff import read_claims
    rev = subprocess.run(["git", "-C", str(repo), "rev-parse", "--verify", "--quiet", f"{spec}^{{commit}}"],
                         capture_output=True, text=True)
    if rev.returncode != 0:
        raise FileNotFoundError(f"diff: {spec!r} is neither a path nor a git revision of {repo}")
    sha = rev.stdout.strip()
    tmp = tempfile.mkdtemp(prefix="replicate-rev-")
    log = Path(tempfile.gettempdir()) / f"replicate-rev-{sha[:12]}-{os.getpid()}.log"
    added = subprocess.run(["git", "-C", str(repo), "worktree", "add", "--detach", tmp, sha],
                           capture_output=True, text=True)
    if added.returncode != 0:
        os.rmdir(tmp)
        raise FileNotFoundError(f"diff: cannot check out {spec!r}: {added.stderr.strip().splitlines()[-1:]}")
    try:
        cmd = [sys.executable, "-m", "replication.cli", "--cores", "all"]
        if configfile is not None:
            cmd += ["--configfile", str(Path(configfile).resolve())]
        t0 = time.perf_counter()
        with open(log, "w") as fh:
            status = subprocess.call(cmd, cwd=tmp, stdout=fh, stderr=subprocess.STDOUT,
                                     env={**os.environ, "PYTHONPATH": tmp})
        if status != 0:
            raise ConfigError(f"diff: building revision {spec!r} ({sha[:12]}) failed with exit status {status}; "
                              f"its log is {log}")
        print(f"replicate diff: built {spec} ({sha[:12]}) in {time.perf_counter() - t0:.0f} s", file=sys.stderr)
        log.unlink()
        from .claims.diff import read_verdicts
        return read_claims(Path(tmp) / "results"), read_verdicts(Path(tmp) / "results")
    finally:
        subprocess.run(["git", "-C", str(repo), "worktree", "remove", "--force", tmp], capture_output=True)


def _side(spec, repo, configfile):
    """A diff side, (claims, verdicts or None): "paper", a path, or a git revision."""
    from .claims.diff import paper_side, read_claims, read_verdicts
    if spec == "paper":
        return paper_side(), None
    if Path(spec).exists():
        return read_claims(spec), read_verdicts(spec)
    return _build_revision(spec, repo, configfile)


def diff_main(args, workdir):
    """``replicate diff``; returns the exit status."""
    from .claims.diff import (DEFAULT_RTOL, diff_claims, diff_verdicts, read_claims, read_verdicts, render,
                              render_verdicts, write_baseline, write_verdict_baseline)
    ns = diff_parser().parse_args(args)
    if len(ns.sides) > 2:
        raise UsageError(f"replicate diff: expected at most two sides (A B), got {len(ns.sides)}")
    if (ns.baseline or ns.update_baseline) and ns.sides:
        raise UsageError("replicate diff: --baseline and --update-baseline take no sides")
    rtol = DEFAULT_RTOL if ns.rtol is None else ns.rtol
    if not 0 <= rtol < 1:
        raise UsageError(f"replicate diff: --rtol: expected a number in [0, 1), got {rtol!r}")
    current = workdir / "results"
    if ns.update_baseline:
        write_baseline(read_claims(current), workdir / BASELINE)
        print(f"wrote {workdir / BASELINE}")
        v, vpath = read_verdicts(current), (workdir / BASELINE).with_name("verdicts.json")
        if v is not None:
            write_verdict_baseline(v, vpath)
            print(f"wrote {vpath}")
        elif vpath.exists():
            vpath.unlink()                    # never leave verdicts of another run beside the claims
            print(f"removed {vpath} (./results has no verdicts.csv)")
        return 0
    a_is_paper = False
    if ns.baseline:
        a, b = read_claims(workdir / BASELINE), read_claims(current, require_manifest=True)
        va, vb = read_verdicts(workdir / BASELINE), read_verdicts(current)
    else:
        # no side: the paper beside ./results (a listing); one side: it against ./results (the gate)
        sides = ns.sides or ["paper"]
        if len(sides) == 2 and sides[1] == "paper":
            raise UsageError("replicate diff: the paper can only be side A (B is a run); "
                             "`replicate diff paper RUN` lists a run beside the published values")
        repo = find_workflow()
        a_is_paper = sides[0] == "paper"
        a, va = _side(sides[0], repo, ns.configfile)
        b, vb = (_side(sides[1], repo, ns.configfile) if len(sides) > 1
                 else (read_claims(current, require_manifest=True), read_verdicts(current)))
    result = diff_claims(a, b, rtol=rtol, a_is_paper=a_is_paper)
    text = render(result, ns.format, only_changed=ns.changed)
    vd = diff_verdicts(va, vb) if (va is not None and vb is not None and not a_is_paper) else None
    if ns.format == "json":
        data = json.loads(text)
        data["verdicts"] = render_verdicts(vd, "json") if vd is not None else None
        text = json.dumps(data, indent=1)
    elif vd is not None:
        text += render_verdicts(vd, ns.format)
    elif not a_is_paper:
        text += "verdicts: not compared (a side has no verdicts table)\n"
    sys.stdout.write(text)
    status = result.exit_code(ns.fail_on)
    if vd is not None and (vd.worse if ns.fail_on == "worse" else vd.changed):
        status = 1
    return status


def figures_main(args, workdir):
    """``replicate figures``; returns the exit status."""
    from .report.figure_baseline import check_figures, update_baseline
    ap = _Parser(prog="replicate figures", description="Compare figures/ with a baseline.")
    ap.add_argument("--baseline", type=Path, default=workdir / FIGURE_BASELINE, metavar="DIR")
    ap.add_argument("--update-baseline", action="store_true")
    ns = ap.parse_args(args)
    if not any((workdir / "figures").glob("*.png")):
        raise UsageError(f"replicate figures: no figures in {workdir / 'figures'}; run `replicate` first")
    if ns.update_baseline:
        entry = update_baseline(workdir / "figures", ns.baseline)
        print(f"wrote {len(entry)} figures and their hashes to {ns.baseline}")
        return 0
    if not ns.baseline.is_dir() or not any(ns.baseline.glob("*.png")):
        raise UsageError(f"replicate figures: --baseline: expected a folder of baseline figures, got {str(ns.baseline)!r}")
    checks = check_figures(workdir / "figures", ns.baseline, workdir / "artifacts" / "figure-diffs")
    for c in checks:
        print(f"{c.name:24s} {c.outcome:10s} {c.detail}")
    return 0 if all(c.ok for c in checks) else 1


def report_main(args, workdir):
    """``replicate report``; returns the exit status. A report that does not match its manifest
    (edited, truncated, without one) is refused with one line naming it (exit 2), never shown."""
    from .manifests import read_verified
    ap = _Parser(prog="replicate report", description="Print or open the report's path.")
    ap.add_argument("--open", action="store_true")
    ns = ap.parse_args(args)
    report = workdir / "report" / "index.html"
    if not report.is_file():
        raise UsageError(f"replicate report: no report at {report}; run `replicate` first")
    read_verified(report, kind="report")
    if ns.open:
        import webbrowser
        webbrowser.open(report.as_uri())
    print(report)
    return 0


def run_main(args, workdir):
    """``replicate [run]``: validate the configuration, then run Snakemake; returns its status."""
    own, extra = _split_extra(args)
    ns = run_parser().parse_args(own)
    base = find_workflow()
    configfile = ns.configfile
    if configfile is None:
        default = workdir / "config" / "config.yaml"
        configfile = default if default.is_file() else base / "config" / "config.yaml"
    config = load_config(configfile, dict(ns.config))
    snake = ["--cores", ns.cores]
    if ns.dry_run:
        snake.append("--dry-run")
    if ns.workflow_profile:
        snake += ["--workflow-profile", ns.workflow_profile]
    snake += ns.targets
    # An interrupted run leaves Snakemake's incomplete markers; tables are written
    # atomically, so rerunning those jobs is always safe: resume without asking.
    if "--rerun-incomplete" not in extra and "--ri" not in extra:
        snake.append("--rerun-incomplete")
    check_registry()
    maintenance = any(a in extra for a in ("--unlock", "--list", "-l", "--list-rules", "--cleanup-metadata"))
    if not ns.dry_run and not maintenance:
        check_lock(workdir)
    if not maintenance:
        rebuild_damaged(workdir, base, dry_run=ns.dry_run)
    if not (workdir / "Snakefile").is_file():
        # Outside a checkout the workflow of the installed package runs here (Snakemake's
        # --directory): results/, figures/ and report/ are written in this folder.
        print(f"replicate: running the workflow of {base} in {workdir} (results/, figures/, report/ go here)",
              file=sys.stderr)
    with tempfile.TemporaryDirectory(prefix="replicate-") as tmp:
        cfg_path = Path(tmp) / "config.yaml"
        cfg_path.write_text(yaml.safe_dump(config, sort_keys=False))
        cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(base / "Snakefile"),
               "--directory", str(workdir), "--configfile", str(cfg_path)] + snake + extra
        status = run_forwarding_signals(cmd)
    report = workdir / "report" / "index.html"
    if status == 0 and not ns.dry_run and report.is_file():
        print(f"Report: {report}")
    return status


def main(argv=None):
    """Entry point of ``replicate``; returns the process exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] in ("-h", "--help", "help"):
        print(USAGE.strip())
        return 0
    command = "run"
    if argv and not argv[0].startswith("-"):
        command = argv.pop(0)
        if command not in SUBCOMMANDS:
            print(f"replicate: unknown subcommand {command!r}; expected one of {', '.join(SUBCOMMANDS)}",
                  file=sys.stderr)
            return 2
    handler = {"run": run_main, "diff": diff_main, "report": report_main, "figures": figures_main}[command]
    try:
        return handler(argv, Path(os.getcwd()))
    except (ConfigError, FileNotFoundError, ValueError) as exc:
        message = str(exc)
        print(message if message.startswith("replicate") else f"replicate: {message}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
