import pytest

from replication.registry import load_registry

#: Beam data of Sec. 4 as printed (SI units).
PAPER = dict(E=210e9, I=39.1e-12, rho=0.585, length=1.0, J_tot=0.39, m_p=0.25)


@pytest.fixture(scope="session")
def registry():
    return load_registry()


@pytest.fixture
def paper_beam():
    return dict(PAPER)
