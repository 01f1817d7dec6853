"""Figure regression: compare regenerated figures with a committed baseline.

The baseline is a folder of PNGs plus ``hashes.json``, a hash library keyed by
the matplotlib and FreeType versions: an identical SHA-256 under the same key
passes at once; otherwise the images are compared by RMS difference
(``matplotlib.testing.compare.compare_images``) and a failure saves the diff image.
"""

import hashlib
import json
import shutil
from dataclasses import dataclass
from pathlib import Path

import matplotlib
from matplotlib import ft2font
from matplotlib.testing.compare import compare_images

from ..files import atomic_write

#: RMS tolerance (0-255 grey levels) of the fallback comparison.
RMS_TOL = 2.0


def version_key():
    """The hash library's key: matplotlib and FreeType versions."""
    return f"matplotlib-{matplotlib.__version__}_freetype-{ft2font.__freetype_version__}"


def sha256(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


@dataclass(frozen=True)
class FigureCheck:
    """Outcome for one figure: ``hash`` (identical), ``rms`` (within tolerance), or a failure."""

    name: str
    outcome: str
    detail: str = ""

    @property
    def ok(self):
        return self.outcome in ("hash", "rms")


def check_figures(figure_dir, baseline_dir, diff_dir, tol=RMS_TOL, tolerances=None):
    """Compare every baseline PNG with the regenerated one in ``figure_dir``.

    Parameters
    ----------
    figure_dir, baseline_dir, diff_dir : str or Path
    tol : float
        RMS tolerance of the fallback comparison.
    tolerances : dict, optional
        Figure name -> its own RMS tolerance, at least ``tol`` (:func:`data_accuracy_rms`: a figure
        drawn from results that are determined only to a stated accuracy).

    Returns
    -------
    list of FigureCheck
    """
    figure_dir, baseline_dir, diff_dir = Path(figure_dir), Path(baseline_dir), Path(diff_dir)
    library = json.loads((baseline_dir / "hashes.json").read_text()) if (baseline_dir / "hashes.json").exists() else {}
    known = library.get(version_key(), {})
    out = []
    for expected in sorted(baseline_dir.glob("*.png")):
        actual = figure_dir / expected.name
        if not actual.exists():
            out.append(FigureCheck(expected.name, "missing", f"{actual} was not regenerated"))
            continue
        if known.get(expected.name) == sha256(actual):
            out.append(FigureCheck(expected.name, "hash"))
            continue
        t = max(tol, (tolerances or {}).get(expected.name, tol))
        err = compare_images(str(expected), str(actual), tol=t, in_decorator=True)
        if err is None:
            out.append(FigureCheck(expected.name, "rms"))
            continue
        diff_dir.mkdir(parents=True, exist_ok=True)
        for key in ("diff", "actual", "expected"):
            src = err.get(key)
            if src and Path(src).exists():
                shutil.copy(src, diff_dir / Path(src).name)
        if err.get("diff") and Path(err["diff"]).exists():
            Path(err["diff"]).unlink()           # matplotlib writes it beside the figure: never a figure itself
        out.append(FigureCheck(expected.name, "different", f"RMS {err['rms']:.3g} > {t:.3g} (diff saved in {diff_dir})"))
    return out


def data_accuracy_rms(render, data, perturbed, workdir):
    """The RMS difference (0-255 grey levels) between a figure drawn from ``data`` and from ``perturbed``,
    the same data changed by the accuracy the method that produced them states: the pixel tolerance that
    accuracy implies, computed from the figure itself rather than taken from one machine's output.

    Parameters
    ----------
    render : callable
        ``render(data)`` -> matplotlib Figure.
    data, perturbed
        Arguments of ``render``.
    workdir : str or Path
        Where the two images are written.
    """
    import matplotlib.pyplot as plt
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, d in (("a.png", data), ("b.png", perturbed)):
        fig = render(d)
        fig.savefig(workdir / name, metadata={"Software": None})
        plt.close(fig)
        paths.append(str(workdir / name))
    err = compare_images(paths[0], paths[1], tol=0, in_decorator=True)
    return 0.0 if err is None else float(err["rms"])


def update_baseline(figure_dir, baseline_dir):
    """Copy the PNGs of ``figure_dir`` into the baseline and record their hashes under this version key."""
    figure_dir, baseline_dir = Path(figure_dir), Path(baseline_dir)
    baseline_dir.mkdir(parents=True, exist_ok=True)
    lib_path = baseline_dir / "hashes.json"
    library = json.loads(lib_path.read_text()) if lib_path.exists() else {}
    entry = {}
    for png in sorted(figure_dir.glob("*.png")):
        if png.name.endswith("-failed-diff.png"):
            continue                             # a comparison's diff image, not a figure
        shutil.copy(png, baseline_dir / png.name)
        entry[png.name] = sha256(png)
    library[version_key()] = entry
    with atomic_write(lib_path) as tmp:
        tmp.write_text(json.dumps(library, indent=1, sort_keys=True) + "\n")
    return entry
