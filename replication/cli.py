"""The ``replicate`` command.

    replicate [run] [--configfile FILE] [--config KEY=VALUE ...] [SNAKEMAKE OPTIONS]
        Validate the configuration, then run the Snakemake workflow (all cores by
        default; an interrupted run resumes: jobs Snakemake marked incomplete rerun). ``--config`` takes dotted keys (``model.payload_mass=0.3``); any
        other option (``-n``, ``--forcerun RULE``, ``--cores N`` ...) goes to
        Snakemake unchanged.
    replicate diff [A] [B] [--baseline | --update-baseline] [--format text|md|json] [--changed]
        Compare claims: A defaults to the paper, B to ./results. A and B may be a
        results directory, a claims.csv, a JSON baseline or a git revision (built in
        a temporary worktree). --baseline compares ./results with
        tests/baseline/claims.json; --update-baseline rewrites it. Exit 1 when a
        claim got worse.
    replicate report [--open]
        Print (or open) the path of report/index.html.
    replicate figures [--baseline DIR] [--update-baseline]
        Compare figures/ with a baseline (default tests/baseline/figures/fast, the
        figures of `replicate --configfile config/fast.yaml`): hash library, then RMS;
        --update-baseline copies figures/ there and records their hashes.

Bad input exits with status 2 and one line naming the problem, before anything
is written.
"""

import os
import subprocess
import sys
import tempfile
from pathlib import Path

import yaml

from .config import load_config
from .errors import ConfigError

USAGE = __doc__


def find_workflow(start=None):
    """The directory holding the ``Snakefile``: the current directory or, for an
    editable install, the repository the package lives in."""
    for d in (Path(start or os.getcwd()), Path(__file__).resolve().parent.parent):
        if (d / "Snakefile").is_file():
            return d
    raise FileNotFoundError("replicate: no Snakefile in the current directory or beside the package")


def _split_args(argv):
    configfile, overrides, rest = None, {}, []
    args = list(argv)
    if args and args[0] == "run":
        args = args[1:]
    i = 0
    while i < len(args):
        a = args[i]
        if a in ("--configfile", "--configfiles"):
            if i + 1 >= len(args):
                raise ConfigError(f"{a}: expected a file name")
            configfile, i = args[i + 1], i + 2
            continue
        if a.startswith("--configfile="):
            configfile, i = a.split("=", 1)[1], i + 1
            continue
        if a in ("--config", "-C"):
            i += 1
            while i < len(args) and not args[i].startswith("-"):
                if "=" not in args[i]:
                    raise ConfigError(f"--config: expected KEY=VALUE, got {args[i]!r}")
                k, v = args[i].split("=", 1)
                overrides[k] = yaml.safe_load(v)
                i += 1
            continue
        rest.append(a)
        i += 1
    return configfile, overrides, rest


BASELINE = Path("tests") / "baseline" / "claims.json"


def _side(spec, workdir):
    """Resolve a diff side: "paper", a path, or a git revision (built in a temporary worktree)."""
    from .claims.diff import paper_side, read_claims
    if spec == "paper":
        return paper_side()
    if Path(spec).exists():
        return read_claims(spec)
    rev = subprocess.run(["git", "-C", str(workdir), "rev-parse", "--verify", "--quiet", f"{spec}^{{commit}}"],
                         capture_output=True, text=True)
    if rev.returncode != 0:
        raise FileNotFoundError(f"diff: {spec!r} is neither a path nor a git revision")
    tmp = tempfile.mkdtemp(prefix="replicate-rev-")
    subprocess.run(["git", "-C", str(workdir), "worktree", "add", "--detach", tmp, rev.stdout.strip()],
                   check=True, capture_output=True)
    try:
        subprocess.run([sys.executable, "-m", "replication.cli", "--cores", "all"], cwd=tmp, check=True,
                       env={**os.environ, "PYTHONPATH": tmp})
        return read_claims(Path(tmp) / "results")
    finally:
        subprocess.run(["git", "-C", str(workdir), "worktree", "remove", "--force", tmp], capture_output=True)


def diff_main(args, workdir):
    """``replicate diff``; returns the exit status."""
    import argparse

    from .claims.diff import diff_claims, read_claims, render, write_baseline
    ap = argparse.ArgumentParser(prog="replicate diff", add_help=True)
    ap.add_argument("sides", nargs="*")
    ap.add_argument("--baseline", action="store_true")
    ap.add_argument("--update-baseline", action="store_true")
    ap.add_argument("--format", default="text")
    ap.add_argument("--changed", action="store_true", help="only rows that changed")
    ns = ap.parse_args(args)
    if ns.format not in ("text", "md", "json"):
        raise ConfigError(f"--format: expected text, md or json, got {ns.format!r}")
    if len(ns.sides) > 2:
        raise ConfigError(f"diff: expected at most two sides (A B), got {len(ns.sides)}")
    current = workdir / "results"
    if ns.update_baseline:
        write_baseline(read_claims(current), workdir / BASELINE)
        print(f"wrote {workdir / BASELINE}")
        return 0
    if ns.baseline:
        a, b = read_claims(workdir / BASELINE), read_claims(current)
    else:
        sides = (["paper"] + ns.sides) if len(ns.sides) < 2 else ns.sides
        a = _side(sides[0], workdir)
        b = _side(sides[1], workdir) if len(sides) > 1 else read_claims(current)
    result = diff_claims(a, b)
    sys.stdout.write(render(result, ns.format, only_changed=ns.changed))
    return result.exit_code


def main(argv=None):
    """Entry point of ``replicate``; returns the process exit status."""
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] in ("-h", "--help", "help"):
        print(USAGE.strip())
        return 0
    if argv and argv[0] == "diff":
        try:
            return diff_main(argv[1:], Path(os.getcwd()))
        except (ConfigError, FileNotFoundError, ValueError) as exc:
            print(f"replicate: {exc}", file=sys.stderr)
            return 2
    if argv and argv[0] == "figures":
        from .report.figure_baseline import check_figures, update_baseline
        wd = Path(os.getcwd())
        base = wd / "tests" / "baseline" / "figures" / "fast"
        if "--baseline" in argv[1:]:
            i = argv.index("--baseline")
            if i + 1 >= len(argv):
                print("replicate: --baseline: expected a directory", file=sys.stderr)
                return 2
            base = Path(argv[i + 1])
        if not any((wd / "figures").glob("*.png")):
            print(f"replicate: no figures in {wd / 'figures'}; run `replicate` first", file=sys.stderr)
            return 2
        if "--update-baseline" in argv[1:]:
            entry = update_baseline(wd / "figures", base)
            print(f"wrote {len(entry)} figures and their hashes to {base}")
            return 0
        checks = check_figures(wd / "figures", base, wd / "artifacts" / "figure-diffs")
        for c in checks:
            print(f"{c.name:24s} {c.outcome:10s} {c.detail}")
        return 0 if all(c.ok for c in checks) else 1
    if argv and argv[0] == "report":
        report = Path(os.getcwd()) / "report" / "index.html"
        if not report.is_file():
            print(f"replicate: no report at {report}; run `replicate` first", file=sys.stderr)
            return 2
        if "--open" in argv[1:]:
            import webbrowser
            webbrowser.open(report.as_uri())
        print(report)
        return 0
    try:
        workdir = Path(os.getcwd())
        base = find_workflow()
        configfile, overrides, rest = _split_args(argv)
        if configfile is None:
            default = workdir / "config" / "config.yaml"
            configfile = default if default.is_file() else base / "config" / "config.yaml"
        config = load_config(configfile, overrides)
    except (ConfigError, FileNotFoundError) as exc:
        print(f"replicate: {exc}", file=sys.stderr)
        return 2
    if not any(a in ("--cores", "-c", "-j", "--jobs") or a.startswith(("--cores=", "--jobs="))
               for a in rest):
        rest = ["--cores", "all"] + rest
    # An interrupted run leaves Snakemake's incomplete markers; tables are written
    # atomically, so rerunning those jobs is always safe: resume without asking.
    if "--rerun-incomplete" not in rest and "--ri" not in rest:
        rest = ["--rerun-incomplete"] + rest
    with tempfile.TemporaryDirectory(prefix="replicate-") as tmp:
        cfg_path = Path(tmp) / "config.yaml"
        cfg_path.write_text(yaml.safe_dump(config, sort_keys=False))
        cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(base / "Snakefile"),
               "--directory", str(workdir), "--configfile", str(cfg_path)] + rest
        status = subprocess.call(cmd)
    dry = any(a in ("-n", "--dry-run", "--dryrun") for a in rest)
    report = workdir / "report" / "index.html"
    if status == 0 and not dry and report.is_file():
        print(f"Report: {report}")
    return status


if __name__ == "__main__":
    sys.exit(main())
