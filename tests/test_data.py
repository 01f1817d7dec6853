"""The vendored test data: present, unchanged since copying, documented, and the only data tests read."""

import hashlib
import json
import re
from pathlib import Path

import pytest

TESTS = Path(__file__).resolve().parent
DATA = TESTS / "data"
CASES = DATA / "reference-cases"
README = (DATA / "README.md").read_text()


def _readme_sums():
    return dict((name, digest) for digest, name in re.findall(r"^\s+([0-9a-f]{64})\s+(\S+\.json)$", README, re.M))


def _names_used_by_tests():
    used = set()
    for path in TESTS.rglob("*.py"):
        used |= set(re.findall(r"\bcase\(\"([A-Za-z0-9_]+)\"\)", path.read_text()))
    return used


def test_every_case_a_test_reads_is_vendored():
    used = _names_used_by_tests()
    assert len(used) >= 9                                    # the robust tests read nine cases
    missing = sorted(n for n in used if not (CASES / f"{n}.json").is_file())
    assert not missing, f"tests read reference cases that are not in {CASES}: {missing}"


def test_readme_lists_every_vendored_file_with_its_checksum():
    files = {p.name for p in CASES.glob("*.json")}
    sums = _readme_sums()
    assert set(sums) == files, f"README checksum list {sorted(sums)} != files {sorted(files)}"
    for name in files:
        assert f"`{name}`" in README, f"{name} has no row in tests/data/README.md"
        got = hashlib.sha256((CASES / name).read_bytes()).hexdigest()
        assert got == sums[name], f"{name} differs from the copy recorded in tests/data/README.md"


@pytest.mark.parametrize("path", sorted(CASES.glob("*.json")), ids=lambda p: p.stem)
def test_each_case_names_its_source(path):
    d = json.loads(path.read_text())
    assert d["id"] == path.stem
    assert d["source"] and {"inputs", "expected", "tolerance"} <= set(d)


def test_no_test_reads_outside_the_repository():
    """No test names the project's shared directory, climbs above the repository, or uses an absolute data path."""
    bad = re.compile(r"parents\[[2-9]\]|[\"']\.\.[/\"']|[\"']/work/|shared[\"'/]\s*/|\"shared\"|'shared'")
    offenders = [f"{p.relative_to(TESTS)}:{i}" for p in TESTS.rglob("*.py") if p.name != "test_data.py"
                 for i, line in enumerate(p.read_text().splitlines(), 1) if bad.search(line)]
    assert not offenders, offenders
