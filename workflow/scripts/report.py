"""Thin adapter: rule `report`."""
from pathlib import Path

from replication.config import validate_config
from replication.manifests import write_with_manifest
from replication.claims.readings import ALL_AXES
from replication.claims.registry import load_registry
from replication.report.page import build_context, git_commit, render_report, rule_times, stage_tables
from replication.report.page import redesign_context
from replication.tables import read_json, read_table

inp, out, p = snakemake.input, snakemake.output, snakemake.params  # noqa: F821
claims = read_table(inp.claims, dtype={a: str for a in ALL_AXES} | {"published": str, "replicated": str},
                     keep_default_na=False)
figures = {Path(f).stem: f for f in inp.figures}
config = validate_config(dict(p.config))
tables = stage_tables({k: read_table(inp[k]) for k in ("history", "hsv", "unit_gain", "timeresp", "pid_gains",
                                                   "mu_controllers", "synthesis", "realbox_margins")},
                      config)
facts = {f: read_table(f) for f in inp.facts}
ctx = build_context(claims, load_registry(inp.registry), config, figures, commit=git_commit(p.basedir),
                    montecarlo=read_table(inp.montecarlo), tables=tables,
                    timings=rule_times(Path(inp.claims).parent / "benchmarks"),
                    verdicts=read_table(inp.verdicts, keep_default_na=False),
                    redesign=redesign_context(read_table(inp.redesign_summary), read_table(inp.redesign_bisection),
                                              read_json(inp.redesign_controller, ("plant", "controllers"))),
                    fact_tables=facts)
html = render_report(ctx)
with write_with_manifest(out.html, format="html") as tmp:     # verified before every run, like the tables
    tmp.write_text(html, encoding="utf-8")
with open(snakemake.log[0], "w") as fh:  # noqa: F821
    fh.write(f"report: {out.html}\n")
