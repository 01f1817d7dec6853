"""The report's table sort: its comparator (JavaScript, run by node) is a total order."""

import itertools
import json
import re
import shutil
import subprocess
from pathlib import Path

import pytest

TEMPLATE = Path(__file__).resolve().parent.parent / "replication" / "report" / "templates" / "report.html.j2"
NODE = shutil.which("node") or shutil.which("nodejs")
CELLS = ["3", "-2.5", "10", "1e3", "0", "-0", "inf", "-inf", "Infinity", "∞", "NaN", "nan", "", "holds",
         "undefined", "stable", "10.00", " 7 ", "1.5 s", "-inf", "3"]


def _comparator_source():
    text = TEMPLATE.read_text(encoding="utf-8")
    m = re.search(r"// BEGIN compareCells.*?\n(.*?)// END compareCells", text, re.S)
    assert m, "report.html.j2: expected the comparator between '// BEGIN compareCells' and '// END compareCells'"
    return m.group(1)


@pytest.mark.skipif(NODE is None, reason="node is not installed: the comparator cannot be run")
def test_compare_cells_is_a_total_order_numbers_then_nan_then_text():
    script = _comparator_source() + f"""
var cells = {json.dumps(CELLS)};
var table = cells.map(function (x) {{ return cells.map(function (y) {{ return compareCells(x, y); }}); }});
var sorted = cells.slice().sort(compareCells);
console.log(JSON.stringify({{table: table, sorted: sorted}}));
"""
    out = json.loads(subprocess.run([NODE, "-e", script], capture_output=True, text=True, check=True).stdout)
    c = {(x, y): v for x, row in zip(CELLS, out["table"]) for y, v in zip(CELLS, row)}
    for x, y in itertools.product(CELLS, repeat=2):
        assert c[x, y] == -c[y, x], (x, y)                                   # antisymmetric
        assert (c[x, y] == 0) == (x == y), (x, y)                            # equal only when identical
    for x, y, z in itertools.product(CELLS, repeat=3):
        if c[x, y] <= 0 and c[y, z] <= 0:
            assert c[x, z] <= 0, (x, y, z)                                   # transitive
    s = out["sorted"]
    numeric = ["-inf", "-inf", "-2.5", "-0", "0", "3", "3", " 7 ", "10", "10.00", "1e3"]
    assert s[:len(numeric)] == numeric
    assert set(s[len(numeric):len(numeric) + 3]) == {"inf", "Infinity", "∞"}
    assert set(s[len(numeric) + 3:len(numeric) + 5]) == {"NaN", "nan"}
    assert set(s[len(numeric) + 5:]) == {"", "holds", "undefined", "stable", "1.5 s"}
