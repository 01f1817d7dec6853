import json
from pathlib import Path

import control
import numpy as np
import pytest

#: Reference cases vendored into the repository (provenance in tests/data/README.md).
CASES = Path(__file__).resolve().parent.parent / "data" / "reference-cases"


def case(name):
    """The vendored reference case ``name``; a missing file is a failure, not a skip."""
    path = CASES / f"{name}.json"
    if not path.is_file():
        raise FileNotFoundError(f"vendored reference case {path} is missing (see tests/data/README.md)")
    return json.loads(path.read_text())


def ss_from(d, D=None):
    A, B, C = (np.array(d[k], dtype=float) for k in "ABC")
    Dm = np.array(d["D"], dtype=float) if d.get("D") is not None else np.zeros((C.shape[0], B.shape[1]))
    return control.ss(A, B, C, Dm if D is None else D)


def seeded_rss(seed, *args, **kwargs):
    """``control.rss(*args, **kwargs)`` drawn from numpy's global RandomState (the only one control.rss
    uses) seeded with ``seed``, and that state restored afterwards: the system does not depend on which
    tests ran before, and the draw does not change what later tests draw."""
    state = np.random.get_state()
    try:
        np.random.seed(seed)
        return control.rss(*args, **kwargs)
    finally:
        np.random.set_state(state)


def rp_plant():
    """SISO robust-performance problem: multiplicative input uncertainty W_I,
    performance W_P on the output, control weight W_U.
    Inputs [w_delta, d, u], outputs [z_delta, z_p, z_u, y]."""
    G = control.ss(control.tf([3.0], [1.0, 0.5, 1.0]) * control.tf([1], [0.1, 1]))
    WI = control.ss(control.tf([1, 0.2], [0.5, 1]))
    WP = control.ss(control.tf([0.5, 1.0], [1.0, 0.01]))
    WU = control.ss(control.tf([0.1], [1]))
    parts = [control.ss(G.A, G.B, G.C, G.D, inputs=["ug"], outputs=["yg"]),
             control.summing_junction(["u", "wd"], "ug"),
             control.summing_junction(["yg", "d"], "yp"),
             control.ss(WI.A, WI.B, WI.C, WI.D, inputs=["u"], outputs=["zd"]),
             control.ss(WP.A, WP.B, WP.C, WP.D, inputs=["yp"], outputs=["zp"]),
             control.ss(WU.A, WU.B, WU.C, WU.D, inputs=["u"], outputs=["zu"]),
             control.ss([], [], [], [[-1.0]], inputs=["yp"], outputs=["y"])]
    P = control.interconnect(parts, inputs=["wd", "d", "u"], outputs=["zd", "zp", "zu", "y"])
    return control.ss(P.A, P.B, P.C, P.D)
