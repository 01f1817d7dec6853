"""The workflow end to end in a temporary directory, and bad input at the command line."""

import os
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


@pytest.mark.parametrize("args, needle", [
    (("--cores", "0"), "--cores"),
    (("--cores", "many"), "--cores"),
    (("--config", "novalue"), "KEY=VALUE"),
    (("--config", "model.payload_mass=[1,"), "model.payload_mass"),
    (("--config=model.payload_mass=-1",), "model.payload_mass"),
    (("--configfile", "."), "--configfile"),
    (("--configfiles", "a.yaml", "b.yaml"), "--configfiles"),
    (("--forcerun", "mu"), "--forcerun"),                    # Snakemake options go after --
    (("diif",), "diif"),
    (("--cores", "1", "results/modal/quantities.csv", "--bogus"), "--bogus"),
    (("figures", "--baseline", "nowhere"), "figures"),
    (("report",), "report"),
])
def test_bad_command_line_exits_2_with_one_line_and_writes_nothing(tmp_path, args, needle):
    r = replicate(tmp_path, *args)
    assert r.returncode == 2, (r.stdout, r.stderr)
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and needle in lines[0], r.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("sub", ["diff", "figures", "report", "run"])
def test_subcommand_help(tmp_path, sub):
    r = replicate(tmp_path, sub, "--help")
    assert r.returncode == 0 and f"replicate {sub}" in r.stdout
    assert list(tmp_path.iterdir()) == []


def test_help():
    r = replicate(REPO, "--help")
    assert r.returncode == 0 and "replicate" in r.stdout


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
    # each stage writes exactly the quantities it declares (the names the registry is checked against)
    from replication.stages import QUANTITIES
    for stage in AVAILABLE:
        written = set(pd.read_csv(tmp_path / "results" / stage / "quantities.csv")["quantity"])
        assert written == QUANTITIES[stage], (stage, sorted(written ^ QUANTITIES[stage]))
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
    # realbox and redesign use the printed W_m, W_p and their own weights, never weights.W_u
    assert "rule realbox:" not in out and "rule redesign:" not in out


# ---------------------------------------------------------------- the cache: code inputs

RULE_SCRIPT = re.compile(r'(?ms)^rule (\w+):.*?^    script:\s*\n\s*"\.\./scripts/(\w+)\.py"')

#: The package modules each workflow script imports, found by the standard library's
#: ``modulefinder`` (it reads bytecode, so imports inside functions count too): an oracle
#: independent of the workflow's own ``ast`` walk in ``common.smk``.
_MODULEFINDER = r"""
import json, modulefinder, sys
repo = sys.argv[1]
out = {}
for script in sys.argv[2:]:
    finder = modulefinder.ModuleFinder(path=[repo])      # the package only: third-party imports stay unresolved
    finder.run_script(script)
    out[script] = sorted(m.__file__ for n, m in finder.modules.items()
                         if (n == "replication" or n.startswith("replication.")) and m.__file__)
print(json.dumps(out))
"""


def rule_scripts():
    """Rule name -> its script's stem, read from the rule files."""
    out = {}
    for smk in (REPO / "workflow" / "rules").glob("*.smk"):
        out.update(dict(RULE_SCRIPT.findall(smk.read_text())))
    return out


@pytest.fixture(scope="module")
def script_imports():
    """Rule -> the package files its script imports (``modulefinder``; relative to the repository)."""
    import json
    scripts = rule_scripts()
    paths = [str(REPO / "workflow" / "scripts" / f"{s}.py") for s in scripts.values()]
    p = subprocess.run([sys.executable, "-c", _MODULEFINDER, str(REPO), *paths], capture_output=True, text=True,
                       timeout=300, cwd=REPO)
    assert p.returncode == 0, p.stderr[-3000:]
    files = json.loads(p.stdout)
    rel = lambda f: str(Path(f).resolve().relative_to(REPO))
    return {rule: {rel(f) for f in files[str(REPO / "workflow" / "scripts" / f"{s}.py")]}
            for rule, s in scripts.items()}


def test_every_rule_script_is_found():
    scripts = rule_scripts()
    assert {"modal", "plants", "mu", "claims", "report", "figure_fig06", "montecarlo_gather"} <= set(scripts)
    for s in scripts.values():
        assert (REPO / "workflow" / "scripts" / f"{s}.py").is_file()


def test_rule_code_inputs_are_exactly_what_each_script_imports(fast_run, script_imports):
    """Each rule's Python inputs are its script and exactly the package modules ``modulefinder``
    finds it importing (lazy imports included); its data inputs are the registry, schema and
    template those modules read; a module no script imports is no rule's input."""
    _, _, dry, _, _ = fast_run
    inputs = {rule: {str(Path(f.strip()).resolve().relative_to(REPO)) for f in line.split(":", 1)[1].split(",")
                     if f.strip().startswith(str(REPO))}
              for rule, line in _rule_inputs(dry.stdout + dry.stderr).items()}
    for rule, imported in script_imports.items():
        assert rule in inputs, f"rule {rule} not in the dry run"
        script = f"workflow/scripts/{rule_scripts()[rule]}.py"
        declared = {f for f in inputs[rule] if f.endswith(".py")}
        assert declared == imported | {script}, (f"rule {rule}: missing {sorted(imported - declared)}, "
                                                 f"extra {sorted(declared - imported - {script})}")
    assert "replication/registry.yaml" in inputs["claims"] and "replication/registry.yaml" in inputs["modal"]
    assert "replication/config.schema.yaml" in inputs["modal"]
    assert "replication/report/templates/report.html.j2" in inputs["report"]
    everything = set().union(*inputs.values())
    assert "replication/cli.py" not in everything
    assert "replication/report/figure_baseline.py" not in everything


def _downstream(rules, edges):
    out, todo = set(rules), list(rules)
    while todo:
        r = todo.pop()
        for a, b in edges:
            if a == r and b not in out:
                out.add(b)
                todo.append(b)
    return out


#: Modules edited one after another: imported at the top (weights), lazily (inside a function:
#: paper by the report page and several stages), through a package ``__init__`` (hinf via
#: ``replication.robust``), and a workflow script.
EDITED = ["replication/model/weights.py", "replication/robust/hinf.py", "replication/stages/paper.py",
          "workflow/scripts/pid.py"]


@pytest.mark.slow
def test_editing_a_module_reruns_exactly_its_importers_and_their_downstream(tmp_path, fast_run, script_imports):
    """A copy of the workflow beside a finished fast run: nothing to do; then each module of
    :data:`EDITED` in turn is edited (its mtime moves) and the dry run schedules exactly the
    rules whose scripts import it and the rules downstream of those in the rule graph."""
    import shutil
    run_dir, cfg, _, _, run = fast_run
    assert run.returncode == 0
    work = tmp_path / "copy"
    work.mkdir()
    for name in ("Snakefile", "workflow", "replication", "config"):
        src = REPO / name
        (shutil.copytree(src, work / name, copy_function=shutil.copy2,
                         ignore=shutil.ignore_patterns("__pycache__")) if src.is_dir() else shutil.copy2(src, work / name))
    for name in ("results", "figures", "report"):
        shutil.copytree(run_dir / name, work / name, copy_function=shutil.copy2)
    old = (work / "results" / "claims.csv").stat().st_mtime - 3600      # the code predates the results
    for f in [work / "Snakefile"] + [f for d in ("workflow", "replication", "config") for f in (work / d).rglob("*")
                                      if f.is_file()]:
        os.utime(f, (old, old))
    dry = lambda: replicate(work, "--configfile", str(cfg), "-n", "--cores", "1", "--", "--rerun-triggers", "mtime")
    before = dry()
    assert before.returncode == 0 and "Nothing to be done" in before.stdout + before.stderr, before.stdout[-2000:]

    graph = subprocess.run([sys.executable, "-m", "snakemake", "--snakefile", str(work / "Snakefile"), "--directory",
                            str(work), "--configfile", str(cfg), "--rulegraph"], capture_output=True, text=True)
    assert graph.returncode == 0, graph.stderr[-2000:]
    labels = dict(re.findall(r'(\d+)\[label = "(\w+)"', graph.stdout))
    edges = [(labels[a], labels[b]) for a, b in re.findall(r"(\d+) -> (\d+)", graph.stdout)]

    for module in EDITED:
        target = work / module
        later = old + 7200
        os.utime(target, (later, later))
        after = dry()
        os.utime(target, (old, old))                                      # back to unedited
        assert after.returncode == 0, after.stderr[-2000:]
        scheduled = set(re.findall(r"^(?:local)?rule (\w+):", after.stdout + after.stderr, flags=re.M)) - {"all"}
        importers = {rule for rule, files in script_imports.items() if module in files}
        if module.startswith("workflow/scripts/"):
            importers = {rule for rule, s in rule_scripts().items() if f"workflow/scripts/{s}.py" == module}
        assert importers, f"no rule imports {module}"
        expected = _downstream(importers, edges) - {"all"}
        assert scheduled == expected, (f"editing {module}: scheduled {sorted(scheduled)}, expected "
                                       f"{sorted(expected)} (importers {sorted(importers)})")
