"""Every output a rule writes has a manifest (issue 22): figures and the report as well as tables are
verified before a run (a damaged one is removed and rebuilt) and on read (a damaged one is refused,
naming it). No workflow runs here: the outputs are written through the workflow's own writers."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from replication.errors import OutputError
from replication.manifests import (damaged_outputs, file_problem, manifest_path, read_verified, remove_output,
                                   write_with_manifest)
from replication.report.figures import plt, save_figure
from replication.report.page import figure_data_uri
from replication.runner import rebuild_damaged, workflow_outputs

REPO = Path(__file__).resolve().parent.parent


def _figure():
    fig, ax = plt.subplots(figsize=(2, 1.5))
    ax.plot([0, 1, 2], [1, 0, 1])
    return fig


def _workdir(tmp_path):
    """A working directory with two workflow figures (Figs. 10 and 13), the report and one table."""
    from replication.tables import write_table
    import pandas as pd
    save_figure(_figure(), tmp_path / "figures" / "fig10")
    save_figure(_figure(), tmp_path / "figures" / "fig13")
    with write_with_manifest(tmp_path / "report" / "index.html", format="html") as tmp:
        tmp.write_text("<html><body>report</body></html>\n", encoding="utf-8")
    write_table(pd.DataFrame({"a": [1, 2]}), tmp_path / "results" / "claims.csv")
    return tmp_path


def _truncate(path):
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])


def test_a_figure_saved_through_save_figure_has_a_manifest_that_verifies(tmp_path):
    png, svg = save_figure(_figure(), tmp_path / "figures" / "fig10")
    assert (png.name, svg.name) == ("fig10.png", "fig10.svg")
    for path, fmt in ((png, "png"), (svg, "svg")):
        manifest = json.loads(manifest_path(path).read_text())
        assert manifest["format"] == fmt and manifest["bytes"] == path.stat().st_size
        assert file_problem(path) is None
        assert read_verified(path, kind="figure") == path.read_bytes()
    assert sorted(p.name for p in png.parent.iterdir()) == [".fig10.png.manifest.json", ".fig10.svg.manifest.json",
                                                            "fig10.png", "fig10.svg"]   # no temporary left
    assert damaged_outputs(tmp_path) == []


def test_a_crash_mid_save_leaves_the_old_output_and_its_manifest(tmp_path):
    path = tmp_path / "report" / "index.html"
    with write_with_manifest(path, format="html") as tmp:
        tmp.write_text("old\n")
    before = manifest_path(path).read_text()
    with pytest.raises(RuntimeError, match="disk full"):
        with write_with_manifest(path, format="html") as tmp:
            tmp.write_text("half a rep")
            raise RuntimeError("disk full")
    assert path.read_text() == "old\n" and manifest_path(path).read_text() == before
    assert file_problem(path) is None
    assert sorted(p.name for p in path.parent.iterdir()) == [".index.html.manifest.json", "index.html"]


def test_a_damaged_figure_says_what_was_expected_and_what_was_found(tmp_path):
    png, _ = save_figure(_figure(), tmp_path / "fig")
    size = png.stat().st_size
    _truncate(png)
    problem = file_problem(png)
    assert problem.startswith("content differs from its manifest")
    assert f"expected {size} bytes" in problem and f"got {size // 2} bytes" in problem
    manifest_path(png).write_text("[]")
    assert file_problem(png) == "its manifest is unreadable"
    manifest_path(png).unlink()
    assert file_problem(png).startswith("no manifest")
    assert file_problem(png, require_manifest=False) is None
    assert file_problem(tmp_path / "absent.png") == "missing"


@pytest.mark.parametrize("damage", ["truncate", "delete manifest", "overwrite"])
def test_a_damaged_figure_or_report_is_listed_by_name(tmp_path, damage):
    work = _workdir(tmp_path)
    assert damaged_outputs(work) == []
    victims = [work / "figures" / "fig10.png", work / "figures" / "fig13.svg", work / "report" / "index.html"]
    for path in victims:
        if damage == "truncate":
            _truncate(path)
        elif damage == "delete manifest":
            manifest_path(path).unlink()
        else:
            path.write_bytes(path.read_bytes().replace(b"<", b"[", 1) + b"edited")
    listed = dict(damaged_outputs(work))
    assert sorted(listed) == sorted(victims)
    expected = "no manifest" if damage == "delete manifest" else "content differs from its manifest"
    assert all(why.startswith(expected) for why in listed.values()), listed
    # limited to the patterns given (the runner's: the files the workflow writes)
    assert [p for p, _ in damaged_outputs(work, ["figures/fig10.png"])] == [work / "figures" / "fig10.png"]


def test_the_workflow_outputs_are_its_tables_figures_and_report():
    patterns = workflow_outputs(REPO)
    for expected in ("figures/fig10.png", "figures/fig10.svg", "figures/fig11_redesign.png", "figures/fig18.svg",
                     "report/index.html", "results/claims.csv", "results/montecarlo/chunk_*.csv",
                     "results/redesign/controller.json"):
        assert expected in patterns, expected
    assert not [p for p in patterns if p.endswith((".log", ".tsv"))]       # logs and benchmarks have no manifest


def test_rebuild_damaged_removes_a_damaged_figure_and_report_and_leaves_other_files_alone(tmp_path, capsys):
    work = _workdir(tmp_path)
    fig10, fig13 = work / "figures" / "fig10.png", work / "figures" / "fig13.png"
    report = work / "report" / "index.html"
    _truncate(fig10)
    report.write_text(report.read_text().replace("report", "edited"))
    unrelated = work / "figures" / "sketch.png"                 # not written by the workflow, no manifest
    unrelated.write_bytes(b"\x89PNG not ours")
    notes = work / "report" / "notes.html"
    notes.write_text("<p>mine</p>")
    intact = fig13.read_bytes()

    assert rebuild_damaged(work, REPO, dry_run=True) == [fig10, report]       # -n: named, nothing removed
    err = capsys.readouterr().err
    assert "figures/fig10.png: content differs" in err and "report/index.html: content differs" in err
    assert fig10.is_file() and report.is_file()

    assert rebuild_damaged(work, REPO) == [fig10, report]
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 2 and all("removed, the run rebuilds it" in line for line in lines), lines
    assert lines[0].startswith("replicate: figures/fig10.png: ")
    assert lines[1].startswith("replicate: report/index.html: ")
    assert not fig10.exists() and not manifest_path(fig10).exists()
    assert not report.exists() and not manifest_path(report).exists()
    assert (work / "figures" / "fig10.svg").is_file() and fig13.read_bytes() == intact    # intact outputs stay
    assert unrelated.read_bytes() == b"\x89PNG not ours" and notes.read_text() == "<p>mine</p>"
    assert file_problem(work / "results" / "claims.csv") is None
    assert rebuild_damaged(work, REPO) == [] and capsys.readouterr().err == ""


def test_rebuild_damaged_removes_a_figure_whose_manifest_was_lost(tmp_path, capsys):
    work = _workdir(tmp_path)
    svg = work / "figures" / "fig13.svg"
    manifest_path(svg).unlink()
    assert rebuild_damaged(work, REPO) == [svg]
    assert "figures/fig13.svg: no manifest" in capsys.readouterr().err and not svg.exists()


def test_the_report_refuses_a_damaged_figure_naming_it(tmp_path):
    png, _ = save_figure(_figure(), tmp_path / "figures" / "fig10")
    assert figure_data_uri(png).startswith("data:image/png;base64,")
    _truncate(png)
    with pytest.raises(OutputError) as exc:
        figure_data_uri(png)
    message = str(exc.value)
    assert "\n" not in message and message.startswith(f"figure {png}: content differs from its manifest")
    assert "expected" in message and "got" in message and "rerun `replicate`" in message
    remove_output(png)
    with pytest.raises(OutputError, match=r"^figure .*fig10\.png: missing"):
        figure_data_uri(png)
    other, _ = save_figure(_figure(), tmp_path / "figures" / "fig13")
    manifest_path(other).unlink()
    with pytest.raises(OutputError, match=r"^figure .*fig13\.png: no manifest"):
        figure_data_uri(other)


def test_the_report_builder_embeds_figures_through_the_verified_read():
    """build_context's figures go through figure_data_uri (the source, not a run: building a context
    needs a whole run's tables)."""
    import inspect
    from replication.report import page
    source = inspect.getsource(page.build_context)
    assert "figure_data_uri(p)" in source and "read_bytes" not in source


def test_a_table_manifest_is_written_by_the_same_writer(tmp_path):
    import pandas as pd
    from replication.errors import TableError
    from replication.tables import read_table, write_table
    path = tmp_path / "t.csv"
    write_table(pd.DataFrame({"a": [1, 2, 3]}), path)
    manifest = json.loads(manifest_path(path).read_text())
    assert manifest["rows"] == 3 and manifest["columns"] == ["a"] and manifest["bytes"] == path.stat().st_size
    path.write_text("a\n1\n")
    with pytest.raises(TableError, match=r"expected 3 rows, \d+ bytes, sha256 \w+; got 4 bytes"):
        read_table(path)
    assert issubclass(TableError, OutputError)


def _replicate_report(cwd):
    return subprocess.run([sys.executable, "-m", "replication.cli", "report"], cwd=cwd, capture_output=True,
                          text=True, timeout=120)


def test_replicate_report_refuses_a_damaged_report_naming_it(tmp_path):
    report = tmp_path / "report" / "index.html"
    with write_with_manifest(report, format="html") as tmp:
        tmp.write_text("<html>fine</html>\n")
    ok = _replicate_report(tmp_path)
    assert ok.returncode == 0 and ok.stdout.strip() == str(report), ok.stderr
    report.write_text("<html>edited</html>\n")
    bad = _replicate_report(tmp_path)
    lines = [line for line in bad.stderr.splitlines() if line.strip()]
    assert bad.returncode == 2 and len(lines) == 1, bad.stderr
    assert "report/index.html" in lines[0] and "content differs from its manifest" in lines[0]
    assert report.read_text() == "<html>edited</html>\n"           # refused, not touched
