"""Figures: deterministic bytes; every panel labelled with units; the differences from the printed captions
said on the figure (Fig. 15's controller order taken from its data)."""

import hashlib
import re
import runpy
from pathlib import Path

import control
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

import replication.report.figures as figures
from replication.claims.readings import UNCERTAINTY_AXES, axis_values, baseline
from replication.claims.registry import load_figures
from replication.config import load_config
from replication.report.figures import relative_error_figure, save_figure
from replication.tables import state_space_table, write_table

REPO = Path(__file__).resolve().parent.parent
SCRIPTS = REPO / "workflow" / "scripts"


def _curves(n_plants=2):
    w = np.logspace(-1, 3, 50)
    data = {"omega": w, "W_m": 0.25 * ((w + 1000) / (w + 50)) ** 2}
    for k in range(n_plants):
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


# --- every figure the workflow draws, through its rule's script, from small synthetic tables ---------------

class _Named(list):
    """Snakemake's named lists as the scripts use them: attributes, ``[name]``, iteration, ``keys()``."""

    def __init__(self, items):
        super().__init__(items.values())
        self._items = dict(items)
        self.__dict__.update(items)

    def __getitem__(self, key):
        return self._items[key] if isinstance(key, str) else list.__getitem__(self, key)

    def keys(self):
        return self._items.keys()


def _controller(order):
    """A stable 2 x 2 controller of ``order`` states, as the synthesis stage stores it."""
    A = -np.diag(np.arange(1.0, order + 1))
    return state_space_table(control.ss(A, np.ones((order, 2)), np.ones((2, order)), np.zeros((2, 2))))


def _tables(readings, order=7, pid=False):
    """Synthetic inputs of every figure rule: {table name: DataFrame}."""
    w = np.logspace(-3, 3, 40)
    t = np.linspace(0.0, 5.0, 60)
    step = 1 - np.exp(-t)
    base = baseline(readings)
    plant = {"plant_parameters": base["plant_parameters"]}
    if base["plant_parameters"] != "printed":
        plant.update({a: base[a] for a in ("lambdas", "normalisation", "beam_data", "payload_term")})
    envelope = []
    for f in readings["relative_error"]:
        for z in readings["damping"]:
            sel = axis_values({**plant, "damping": z, "relative_error": f})
            envelope.append(pd.DataFrame({**{a: "*" for a in UNCERTAINTY_AXES}, **sel, "omega": w,
                                          "l1": 0.5 + w / 10, "W_m": 0.25 * ((w + 1000) / (w + 50)) ** 2}))
    loci = []
    for controller in ("eq40", "eq44"):
        for pair in ("11", "22"):
            for gain in (0.1, 1.0, 10.0):
                loci.append({"controller": controller, "pair": pair, "gain": gain, "branch": 0,
                             "real": -0.01 * gain, "imag": gain})
    mu = pd.DataFrame({"omega": w, "np": 1 / w, "rs_upper": 0.2 + 0 * w, "rs_lower": 0.19 + 0 * w,
                       "rp_upper": 1.1 / w, "rp_lower": 1.0 / w, "ks": 0.5 + 0 * w, "wmt": 0.2 + 0 * w,
                       "limit": 0.1 + 0 * w})
    bode = pd.concat([pd.DataFrame({"omega": w, "entry": e, "full": 10 / w, "reduced": 9 / w, "eq40": 8 / w})
                      for e in ("K11", "K12", "K21", "K22")], ignore_index=True)
    time = pd.DataFrame({"t": t, "theta_nominal": 0.6 * step, "theta_perturbed": 0.61 * step,
                         "tip_nominal": 1e-3 * np.sin(t), "tip_perturbed": 2e-3 * np.sin(t),
                         "tau_nominal": np.exp(-t), "tau_perturbed": 1.2 * np.exp(-t),
                         "tip_eq40_perturbed": np.exp(t) * np.sin(3 * t)})
    nan = np.full_like(t, np.nan)
    pids = pd.DataFrame({"t": t, "theta_pid": 0.5 * step if pid else nan, "tip_pid": 1e-3 * np.cos(t) if pid else nan,
                         "tau_pid": 2 * np.exp(-t) if pid else nan, "theta_robust": 0.6 * step,
                         "tip_robust": 1e-3 * np.sin(t), "tau_robust": np.exp(-t)})
    responses = []
    for design in ("dk_box", "eq44"):
        for plant_name, stable in (("nominal", True), ("worst corner", design == "dk_box")):
            responses.append(pd.DataFrame({"design": design, "plant": plant_name, "stable": stable, "t": t,
                                           "theta": 0.6 * step if stable else np.exp(3 * t),
                                           "y_tip": 1e-3 * np.sin(t), "tau": np.exp(-t)}))
    redesign_mu = pd.DataFrame({"design": "dk_box", "omega": w, "rp_mu": 0.9 + 0 * w, "np_mu": 0.5 + 0 * w,
                                "rs_mu": 0.3 + 0 * w})
    return {"uncertainty/figure": _curves(), "uncertainty/envelope": pd.concat(envelope, ignore_index=True),
            "rootlocus/loci": pd.DataFrame(loci), "mu/curves": mu, "synthesis/bode": bode,
            "synthesis/controller": _controller(order), "timeresp/curves": time, "pid/curves": pids,
            "redesign/mu": redesign_mu, "redesign/responses": pd.concat(responses, ignore_index=True)}


#: script -> (inputs: name -> table, outputs: name -> figure key, params)
JOBS = {
    "figure_fig06": ({"figure": "uncertainty/figure", "envelope": "uncertainty/envelope"},
                     {"png": "fig06", "envelope_png": "fig06_envelope"}, ("readings",)),
    "figure_fig08_09": ({"loci": "rootlocus/loci"}, {"fig08": "fig08", "fig09": "fig09"}, ()),
    "figure_fig10_13": ({"curves": "mu/curves"}, {"fig10": "fig10", "fig13": "fig13"}, ()),
    "figure_fig15": ({"bode": "synthesis/bode", "controller": "synthesis/controller"}, {"png": "fig15"}, ()),
    "figure_time": ({"curves": "timeresp/curves"}, {k: k for k in ("fig07", "fig11", "fig12", "fig14")}, ()),
    "figure_pid": ({"curves": "pid/curves"}, {k: k for k in ("fig16", "fig17", "fig18")}, ()),
    "figure_redesign": ({"mu": "redesign/mu", "responses": "redesign/responses"}, {"png": "fig11_redesign"}, ()),
}


def draw_all(tmp_path, monkeypatch, scripts=tuple(JOBS), **kw):
    """Run the figure scripts on synthetic tables; {figure key: open matplotlib Figure} (nothing saved)."""
    cfg = load_config(REPO / "config" / "fast.yaml")
    for name, df in _tables(cfg["readings"], **kw).items():
        write_table(df, tmp_path / "results" / f"{name}.csv")
    drawn = {}
    monkeypatch.setattr(figures, "save_figure", lambda fig, stem: drawn.__setitem__(Path(stem).name, fig))
    for script in scripts:
        inputs, outputs, params = JOBS[script]
        sm = type("Snakemake", (), {})()
        sm.input = _Named({k: str(tmp_path / "results" / f"{v}.csv") for k, v in inputs.items()})
        sm.output = _Named({k: str(tmp_path / "figures" / f"{v}.png") for k, v in outputs.items()})
        sm.params = _Named({p: cfg[p] for p in params})
        sm.log = [str(tmp_path / f"{script}.log")]
        runpy.run_path(str(SCRIPTS / f"{script}.py"), init_globals={"snakemake": sm})
    return drawn


@pytest.fixture(scope="module")
def drawn(tmp_path_factory):
    with pytest.MonkeyPatch.context() as monkeypatch:
        figs = draw_all(tmp_path_factory.mktemp("figures"), monkeypatch)
    yield figs
    plt.close("all")


def texts(fig):
    """Every text the figure shows: suptitle, figure texts, axes titles, texts and legends."""
    out = [fig._suptitle.get_text()] if fig._suptitle is not None else []
    out += [t.get_text() for t in fig.texts]
    for ax in fig.axes:
        out += [ax.get_title(loc) for loc in ("left", "center", "right")] + [t.get_text() for t in ax.texts]
        if ax.get_legend() is not None:
            out += [t.get_text() for t in ax.get_legend().get_texts()]
    return " ".join(" ".join(out).split())                 # wrapped lines joined


UNIT = re.compile(r"\[[^\]]+\]\s*$")


def test_every_figure_is_drawn_and_every_panel_with_data_has_labels_with_units(drawn):
    assert sorted(drawn) == sorted(f.key for f in load_figures())        # every figure the workflow draws
    for key, fig in drawn.items():
        panels = [ax for ax in fig.axes if ax.has_data()]
        assert panels, key
        for ax in panels:
            where = f"{key}, panel {ax.get_title()!r}"
            assert ax.get_xlabel().strip() and ax.get_ylabel().strip(), where
            assert UNIT.search(ax.get_xlabel()) and UNIT.search(ax.get_ylabel()), \
                f"{where}: labels without a unit: {ax.get_xlabel()!r}, {ax.get_ylabel()!r}"


@pytest.mark.parametrize("order", [7, 23])
def test_fig15_names_the_order_of_the_controller_in_its_data(tmp_path, monkeypatch, order):
    fig = draw_all(tmp_path, monkeypatch, ["figure_fig15"], order=order)["fig15"]
    text = texts(fig)
    plt.close("all")
    assert f"order {order}" in text
    assert f"has order {order}, not 16" in text and figures.DIFFERS in text     # the caption's "16-order"


def test_fig15_says_nothing_of_the_order_when_it_is_the_papers():
    w = np.logspace(-2, 2, 10)
    bode = pd.concat([pd.DataFrame({"omega": w, "entry": e, "full": 1 / w, "reduced": 1 / w, "eq40": 1 / w})
                      for e in ("K11", "K12", "K21", "K22")])
    assert figures.controller_order(_controller(16)) == 16
    fig = figures.bode_figure(bode, "Fig. 15", order=16, paper_order="16")
    assert "has order" not in texts(fig) and "order 16" in texts(fig)
    assert "not in the data" in texts(figures.bode_figure(bode, "Fig. 15", order=None, paper_order="16"))
    plt.close("all")


def _styles(fig):
    return [(ln.get_linestyle(), ln.get_marker()) for ln in fig.axes[0].lines]


def test_time_figures_draw_the_captions_line_styles(drawn):
    solid, dashed, circles = ("-", "None"), ("--", "None"), ("-", "o")
    assert _styles(drawn["fig11"]) == [solid, dashed]                    # nominal solid, uncertain dashed
    assert _styles(drawn["fig12"]) == [circles, solid]                   # nominal circles, uncertain solid
    assert _styles(drawn["fig14"]) == [circles, solid]
    assert "Eq. 40" in texts(drawn["fig07"]) and "Eq. 44" in texts(drawn["fig11"])


def test_a_missing_pid_curve_is_said_on_the_figure(drawn, tmp_path, monkeypatch):
    """Figs. 16-18's caption has a PID curve: when the pid stage found none, the figure says so."""
    for key in ("fig16", "fig17", "fig18"):
        assert len(drawn[key].axes[0].lines) == 1
        assert "no PID curve (no stabilising PID within the torque budget was found)" in texts(drawn[key])
    with_pid = draw_all(tmp_path, monkeypatch, ["figure_pid"], pid=True)
    for key in ("fig16", "fig17", "fig18"):
        assert _styles(with_pid[key]) == [("-", "None"), ("--", "None")]   # robust solid, PID dashed
        assert "PID curve" not in texts(with_pid[key])
    plt.close("all")


def test_fig06_says_when_it_does_not_draw_2_to_the_6_plants():
    assert "2 corner plants, not 2^6 = 64" in texts(relative_error_figure(_curves(2), "Fig. 6"))
    assert "corner plants, not" not in texts(relative_error_figure(_curves(64), "Fig. 6"))
    plt.close("all")


def test_a_diverging_response_is_said_on_the_figure():
    """A time figure whose curve grows without bound says so (the caption's plant does not diverge)."""
    import numpy as np
    import pandas as pd
    from replication.report.figures import _diverges, time_figure
    t = np.linspace(0, 20, 2001)
    settled = 1 - np.exp(-t) * np.cos(3 * t)
    growing = np.exp(0.8 * t) * np.sin(3 * t)
    assert not _diverges(t, settled) and _diverges(t, growing)
    fig = time_figure(pd.DataFrame({"t": t, "a": settled, "b": growing}), ["a", "b"], ["nominal", "uncertain"],
                      "y [-]", caption="Figure X.")
    title = fig.axes[0].get_title()
    assert "the uncertain response diverges" in title and "nominal response diverges" not in title
