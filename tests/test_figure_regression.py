"""CI figure regeneration: the fast configuration's figures against tests/baseline/figures."""

from pathlib import Path

import pytest

from replication.report.figure_baseline import check_figures, sha256, update_baseline, version_key

REPO = Path(__file__).resolve().parent.parent
BASELINE = REPO / "tests" / "baseline" / "figures" / "fast"


def _dk_tolerances(tmp):
    """Figures drawn from DK-iteration designs (Fig. 15's controller, the redesign's mu curves and steps):
    musyn keeps an iterate only when it is better by TolPerf (1 %), so their data are determined to that
    accuracy, not to rounding (between BLAS kernels the redesign's curves moved by about 0.1 %). Their pixel
    tolerance is the RMS that a TolPerf change of their data makes in the figure itself
    (:func:`data_accuracy_rms`), never below RMS_TOL."""
    from replication.report.figure_baseline import data_accuracy_rms
    from replication.claims.registry import printed
    from replication.report.figures import bode_figure, controller_order, redesign_figure
    from replication.robust.dk import MusynResult
    from replication.tables import read_table
    tol = MusynResult.__dataclass_fields__["tol_perf"].default
    res = tmp / "results"
    bode = read_table(res / "synthesis" / "bode.csv")
    order = controller_order(read_table(res / "synthesis" / "controller.csv"))
    mu, resp = read_table(res / "redesign" / "mu.csv"), read_table(res / "redesign" / "responses.csv")
    scale = lambda df, cols: df.assign(**{c: df[c] * (1 + tol) for c in cols})
    work = tmp / "tolerance-figures"
    return {
        "fig15.png": data_accuracy_rms(lambda b: bode_figure(b, "Fig. 15", order, printed("dk.order")), bode,
                                       scale(bode, ["full", "reduced"]), work / "fig15"),
        "fig11_redesign.png": data_accuracy_rms(lambda d: redesign_figure(*d, "Fig. 11 (redesign)"), (mu, resp),
                                                (scale(mu, ["rp_mu", "np_mu", "rs_mu"]),
                                                 scale(resp, ["theta", "y_tip", "tau"])), work / "redesign"),
    }


def test_regenerated_figures_match_the_baseline(fast_run):
    tmp, _, _, _, run = fast_run
    assert run.returncode == 0, run.stderr[-2000:]
    if not any(BASELINE.glob("*.png")):
        pytest.fail(f"no figure baseline in {BASELINE}; create it with `replicate --configfile config/fast.yaml && replicate figures --update-baseline`")
    checks = check_figures(tmp / "figures", BASELINE, REPO / "artifacts" / "figure-diffs",
                           tolerances=_dk_tolerances(tmp))
    bad = [c for c in checks if not c.ok]
    assert not bad, "; ".join(f"{c.name}: {c.outcome} {c.detail}" for c in bad)
    assert len(checks) >= 13


def test_hash_library_and_fallback(tmp_path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figs = tmp_path / "figs"
    figs.mkdir()
    for name, y in (("a.png", [0, 1]), ("b.png", [1, 0])):
        fig, ax = plt.subplots(figsize=(2, 2))
        ax.plot(y)
        fig.savefig(figs / name, metadata={"Software": None})
        plt.close(fig)
    base = tmp_path / "base"
    entry = update_baseline(figs, base)
    assert set(entry) == {"a.png", "b.png"} and entry["a.png"] == sha256(figs / "a.png")
    assert all(c.outcome == "hash" for c in check_figures(figs, base, tmp_path / "d"))
    (base / "hashes.json").write_text('{"other-version": {}}')          # another machine's key
    assert all(c.outcome == "rms" for c in check_figures(figs, base, tmp_path / "d"))
    (figs / "b.png").write_bytes((figs / "a.png").read_bytes())          # a real change
    out = {c.name: c for c in check_figures(figs, base, tmp_path / "d")}
    assert out["b.png"].outcome == "different" and any((tmp_path / "d").iterdir())
    assert version_key().startswith("matplotlib-")
