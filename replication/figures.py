"""Figures, drawn from the stage tables (compute and plot are separate).

Output is deterministic: Agg backend, DejaVu Sans, no dates or software
strings in the metadata, a fixed SVG hash salt.
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

STYLE = {"font.family": "DejaVu Sans", "svg.hashsalt": "replication", "font.size": 9,
         "axes.grid": True, "grid.alpha": 0.3, "savefig.dpi": 110}


def relative_error_figure(curves, caption=""):
    """Replicated Fig. 6: |G_p,ij / G_ij - 1| of every corner plant, with |W_m|.

    Parameters
    ----------
    curves : pandas.DataFrame
        The uncertainty stage's ``figure`` table: ``omega``, ``W_m`` and one
        column ``pKK_Gij`` per plant and entry.
    caption : str
        Title line.

    Returns
    -------
    matplotlib.figure.Figure
    """
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(2, 2, figsize=(9, 6.5), sharex=True, sharey=True)
        w = curves["omega"].to_numpy()
        for ax, entry in zip(axes.ravel(), ("G11", "G12", "G21", "G22")):
            cols = [c for c in curves.columns if c.endswith("_" + entry)]
            for c in cols:
                ax.loglog(w, np.clip(curves[c].to_numpy(), 1e-6, 1e6), color="0.45", lw=0.5, alpha=0.6)
            ax.loglog(w, curves["W_m"], color="C3", lw=2, ls="--", label="|W_m| (Eq. 38)")
            ax.set_title(f"{entry}: {len(cols)} corner plants", fontsize=9)
            ax.set_ylim(1e-3, 1e5)
        for ax in axes[1]:
            ax.set_xlabel("frequency [rad/s]")
        for ax in axes[:, 0]:
            ax.set_ylabel("|G_p / G - 1|")
        axes[0, 0].legend(loc="upper right")
        fig.suptitle(caption, fontsize=10)
        fig.tight_layout()
    return fig


def envelope_figure(envelope, readings, caption=""):
    """l_1(omega) against |W_m| for each damping and relative-error reading.

    Parameters
    ----------
    envelope : pandas.DataFrame
        The uncertainty stage's ``envelope`` table.
    readings : list of dict
        Axis values (as stored) selecting one curve each; ``label`` key names it.

    Returns
    -------
    matplotlib.figure.Figure
    """
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(8, 4.8))
        wm = None
        for k, r in enumerate(readings):
            sel = envelope
            for a, v in r.items():
                if a != "label":
                    sel = sel[sel[a].astype(str) == v]
            if sel.empty:
                continue
            ax.loglog(sel["omega"], np.clip(sel["l1"], 1e-6, 1e7), lw=1, color=f"C{k % 10}", label=r["label"])
            wm = sel
        if wm is not None:
            ax.loglog(wm["omega"], wm["W_m"], color="k", lw=2, ls="--", label="|W_m| (Eq. 38)")
        ax.set_xlabel("frequency [rad/s]")
        ax.set_ylabel("l_1(omega) = max over the 64 plants")
        ax.set_ylim(1e-2, 1e6)
        ax.legend(fontsize=7, loc="upper left")
        ax.set_title(caption, fontsize=10)
        fig.tight_layout()
    return fig


def save_figure(fig, stem):
    """Save ``fig`` as ``stem.png`` and ``stem.svg`` with fixed metadata; returns both paths."""
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    paths = []
    with plt.rc_context(STYLE):
        for ext, meta in (("png", {"Software": None}),
                          ("svg", {"Date": None, "Creator": None})):
            path = stem.with_suffix("." + ext)
            tmp = path.with_name(f".{path.name}.tmp")
            fig.savefig(tmp, format=ext, metadata=meta)
            tmp.replace(path)
            paths.append(path)
    plt.close(fig)
    return paths
