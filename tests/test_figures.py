"""Figures are deterministic: the same table gives byte-identical PNG and SVG."""

import hashlib

import numpy as np
import pandas as pd

from replication.report.figures import relative_error_figure, save_figure


def _curves():
    w = np.logspace(-1, 3, 50)
    data = {"omega": w, "W_m": 0.25 * ((w + 1000) / (w + 50)) ** 2}
    for k in range(2):
        for e in ("11", "12", "21", "22"):
            data[f"p{k + 1:02d}_G{e}"] = 0.1 * (k + 1) * np.ones_like(w)
    return pd.DataFrame(data)


def test_figures_are_byte_identical(tmp_path):
    digests = []
    for run in ("a", "b"):
        paths = save_figure(relative_error_figure(_curves(), "test"), tmp_path / run / "fig")
        digests.append([hashlib.sha256(p.read_bytes()).hexdigest() for p in paths])
        svg = paths[1].read_text()
        assert "<dc:date>" not in svg
    assert digests[0] == digests[1]
