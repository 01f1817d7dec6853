"""The ``replicate`` command: validate the configuration, then run the
Snakemake workflow (all cores by default), passing Snakemake options through.

    replicate [run] [--configfile FILE] [--config KEY=VALUE ...] [SNAKEMAKE OPTIONS]

``--config`` takes dotted keys (``model.payload_mass=0.3``). Any other option
(``-n``, ``--forcerun RULE``, ``--cores N`` ...) goes to Snakemake unchanged.
Bad configuration exits with status 2 and one line naming the key, before
anything is written.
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


def main(argv=None):
    """Entry point of ``replicate``; returns the process exit status."""
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] in ("-h", "--help", "help"):
        print(USAGE.strip())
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
