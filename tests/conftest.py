import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

from replication.claims.registry import load_registry

# Hypothesis draws the same examples on every run and machine (derandomize: seeded from each test
# function; no example database replaying what an earlier run on this machine found), and nothing in
# it depends on how fast the machine is (no deadline, no too-slow health check).
settings.register_profile("replication", derandomize=True, database=None, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("replication")

#: Beam data of Sec. 4 as printed (SI units).
PAPER = dict(E=210e9, I=39.1e-12, rho=0.585, length=1.0, J_tot=0.39, m_p=0.25)


@pytest.fixture(scope="session")
def registry():
    return load_registry()


@pytest.fixture
def paper_beam():
    return dict(PAPER)


REPO = Path(__file__).resolve().parent.parent


def replicate(cwd, *args):
    """Run the ``replicate`` command line in ``cwd``."""
    return subprocess.run([sys.executable, "-m", "replication.cli", *args], cwd=cwd,
                          capture_output=True, text=True, timeout=1200)


def pytest_addoption(parser):
    parser.addoption("--no-fast-run", action="store_true",
                     help="deselect the tests of the shared fast-configuration run (the engine, model, stage "
                          "and claims tests alone; benchmarks/tests.py times both)")


def pytest_configure(config):
    """In a pytest-xdist worker, one BLAS thread: the workers already use every core, and OpenBLAS threads
    that wait by spinning would take turns with the other worker's (the subprocess runs keep the default)."""
    if hasattr(config, "workerinput"):
        import importlib
        for name in ("numpy", "scipy.linalg", "slycot"):     # their BLAS libraries: the limit applies to those loaded
            importlib.import_module(name)
        from threadpoolctl import threadpool_limits
        config.stash[_BLAS_LIMIT] = threadpool_limits(1, user_api="blas")


_BLAS_LIMIT = pytest.StashKey()


def pytest_collection_modifyitems(config, items):
    """Groups for ``pytest-xdist --dist loadgroup`` (the README's command runs on every core): a module's
    tests stay on one worker (its module-scoped fixtures are computed once), and every test of the
    shared fast-configuration run goes to one worker, so that run happens once. Those tests come first,
    so that the longest group (the run, about a minute and a half) starts at once beside the others."""
    uses_run = {id(item) for item in items if "fast_run" in getattr(item, "fixturenames", ())}
    if config.getoption("--no-fast-run"):
        config.hook.pytest_deselected(items=[item for item in items if id(item) in uses_run])
        items[:] = [item for item in items if id(item) not in uses_run]
        uses_run = set()
    for item in items:
        group = "fast_run" if id(item) in uses_run else item.nodeid.split("::")[0]
        item.add_marker(pytest.mark.xdist_group(group))
    items.sort(key=lambda item: id(item) not in uses_run)           # stable: the order within each part kept


@pytest.fixture(scope="session")
def fast_run(tmp_path_factory):
    """The fast configuration run once in a fresh directory: (path, dry run, real run)."""
    tmp = tmp_path_factory.mktemp("fast_run")
    cfg = tmp / "fast.yaml"
    shutil.copy(REPO / "config" / "fast.yaml", cfg)
    dry = replicate(tmp, "--configfile", str(cfg), "-n", "--cores", "2")
    existed = (tmp / "results").exists()
    run = replicate(tmp, "--configfile", str(cfg), "--cores", "2")
    return tmp, cfg, dry, existed, run
