"""Figures, drawn from the stage tables (compute and plot are separate).

Output is deterministic: Agg backend, DejaVu Sans, no dates or software
strings in the metadata, a fixed SVG hash salt.
"""

import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..manifests import write_with_manifest  # noqa: E402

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
        fig.suptitle(wrap(caption), fontsize=10)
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
        ax.set_title(wrap(caption, 90), fontsize=9)
        fig.tight_layout()
    return fig


def wrap(caption, width=100):
    """Wrap a caption for a figure title (each line kept under ``width`` characters)."""
    return "\n".join(textwrap.fill(part, width) for part in caption.split("\n"))


def save_figure(fig, stem):
    """Save ``fig`` as ``stem.png`` and ``stem.svg``, each atomically with its manifest.

    Every figure of the workflow is saved here. Each file is written through
    :func:`replication.manifests.write_with_manifest` (``.<name>.manifest.json`` beside it:
    format, bytes, SHA-256), so a figure truncated, edited or left without its manifest is
    rebuilt by ``replicate`` (:func:`replication.runner.rebuild_damaged`) and refused by the
    report (:func:`replication.manifests.read_verified`).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        Closed once saved.
    stem : str or Path
        The path without its suffix; its folder is created if missing.

    Returns
    -------
    list of pathlib.Path
        The PNG and the SVG, in that order. Metadata are fixed (no software strings or dates),
        so the same figure gives the same bytes.
    """
    stem = Path(stem)
    paths = []
    with plt.rc_context(STYLE):
        for ext, meta in (("png", {"Software": None}),
                          ("svg", {"Date": None, "Creator": None})):
            path = stem.with_suffix("." + ext)
            with write_with_manifest(path, format=ext) as tmp:
                fig.savefig(tmp, format=ext, metadata=meta)
            paths.append(path)
    plt.close(fig)
    return paths


def rootlocus_figure(loci, controller, caption=""):
    """Replicated Figs. 8/9: root loci of K_11 G*_11 (a) and K_22 G*_22 (b), unit-gain poles marked.

    Top row: whole loci; bottom row: the strip next to the imaginary axis, where
    the verdicts are decided.
    """
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(2, 2, figsize=(9, 7))
        for col, pair in enumerate(("11", "22")):
            sel = loci[(loci["controller"] == controller) & (loci["pair"].astype(str) == pair)]
            unit = sel[np.isclose(sel["gain"], 1.0)]
            for row, ax in enumerate(axes[:, col]):
                # np.roots does not order branches continuously: draw the locus as points
                ax.plot(sel["real"], sel["imag"], ".", ms=1.5, color="0.35")
                ax.plot(unit["real"], unit["imag"], "x", color="C3", ms=7, mew=2, label="k = 1")
                ax.axvline(0, color="k", lw=0.6)
                ax.set_xlabel("Re")
                if row == 1:
                    ax.set_xlim(-0.05, 0.02)
                    ax.set_title(f"({'ab'[col]}) zoom next to the imaginary axis", fontsize=9)
                else:
                    ax.set_title(f"({'ab'[col]}) K_{pair} G*_{pair}, max Re at k = 1: "
                                 f"{unit['real'].max():.3g}", fontsize=9)
                ax.set_ylabel("Im")
            axes[0, col].legend(loc="upper left", fontsize=8)
        fig.suptitle(wrap(caption), fontsize=10)
        fig.tight_layout()
    return fig


def mu_figure(curves, caption=""):
    """Replicated Fig. 10: NP (dashed), RS (dots) and RP (solid) with lower bounds, and the
    controller-independent bound max(|W_p S|, |W_m T|) >= |W_p||W_m|/(|W_p|+|W_m|)."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(8, 4.8))
        w = curves["omega"]
        ax.loglog(w, curves["np"], "--", color="C0", label="NP: sigma-bar(W_p S)")
        ax.loglog(w, curves["rs_upper"], ":", color="C1", lw=2, label="RS: mu(N_11) upper")
        ax.loglog(w, curves["rs_lower"], ":", color="C1", lw=0.8, label="RS lower")
        ax.loglog(w, curves["rp_upper"], "-", color="C2", label="RP: mu(N) upper")
        ax.loglog(w, curves["rp_lower"], "-", color="C2", lw=0.6, label="RP lower")
        ax.loglog(w, curves["limit"], color="k", lw=1.2, alpha=0.5,
                  label="any controller: max(NP, |W_m T|) >= this")
        ax.axhline(1.0, color="C3", lw=0.8)
        ax.set_xlabel("frequency [rad/s]")
        ax.set_ylabel("mu")
        ax.legend(fontsize=7, loc="lower left")
        ax.set_title(wrap(caption, 90), fontsize=9)
        fig.tight_layout()
    return fig


def ks_figure(curves, caption=""):
    """Replicated Fig. 13: sigma-bar(K-hat S) over frequency with the bound 1."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(8, 4.2))
        ax.loglog(curves["omega"], curves["ks"], color="C0", label="sigma-bar(K-hat S)")
        ax.axhline(1.0, color="C3", lw=0.8, label="1 (Fig. 13's bound)")
        ax.set_xlabel("frequency [rad/s]")
        ax.legend(fontsize=8)
        ax.set_title(wrap(caption, 90), fontsize=9)
        fig.tight_layout()
    return fig


def time_figure(curves, columns, labels, ylabel, caption="", scale=1.0):
    """Time responses (replicated Figs. 7, 11, 12, 14) on a symmetric-log axis, so that
    diverging (unstable) responses stay readable."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(8, 4.2))
        for col, lab, style in zip(columns, labels, ("-", "--", ":")):
            ax.plot(curves["t"], scale * curves[col], style, label=lab)
        ax.set_yscale("symlog", linthresh=1e-3 if scale == 1.0 else 1.0)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=8)
        ax.set_title(wrap(caption, 90), fontsize=9)
        fig.tight_layout()
    return fig


#: Fig. 15 draws no magnitude below this fraction of the largest |K_ij| of our controllers: entries that small
#: are set by rounding (the realization's entries are known to about cond * eps relative to its norm, and the
#: off-diagonal entries of the DK controller sit at 1e-7 to 1e-9 of it), and they changed with the BLAS kernel.
BODE_FLOOR = 1e-6


def bode_figure(bode, caption=""):
    """Replicated Fig. 15: |K_ij| of the full-order and the reduced 2nd-order controller,
    with Eq. 40 for comparison; one magnitude axis for all four entries, from :data:`BODE_FLOOR` times the
    largest magnitude of our controllers (below it: the grey band, numerically zero) to above every curve."""
    top = float(np.nanmax(bode[["full", "reduced"]].to_numpy()))
    floor = BODE_FLOOR * top
    ceiling = 10 * max(top, float(np.nanmax(bode["eq40"].to_numpy())))
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(2, 2, figsize=(9, 6.5), sharex=True)
        for ax, entry in zip(axes.ravel(), ("K11", "K12", "K21", "K22")):
            sel = bode[bode["entry"] == entry]
            ax.loglog(sel["omega"], np.maximum(sel["full"], floor), "-", label="full order (ours)")
            ax.loglog(sel["omega"], np.maximum(sel["reduced"], floor), "--", label="reduced, 2nd order (ours)")
            ax.loglog(sel["omega"], sel["eq40"], ":", color="k", label="Eq. 40")
            ax.axhspan(floor / 10, floor, color="0.85", lw=0)
            ax.set_ylim(floor / 10, ceiling)
            ax.set_title(entry, fontsize=9)
        axes[0, 1].text(0.02, 0.02, f"grey: below {BODE_FLOOR:g} of the largest |K_ij| (rounding level)",
                        transform=axes[0, 1].transAxes, fontsize=7)
        for ax in axes[1]:
            ax.set_xlabel("frequency [rad/s]")
        axes[0, 0].legend(fontsize=7)
        fig.suptitle(wrap(caption), fontsize=10)
        fig.tight_layout()
    return fig


def redesign_figure(mu, responses, caption=""):
    """The redesign (not in the paper): the mu peaks of each DK design over frequency (RP of the
    design problem, NP, RS with the parameters covered by complex blocks) and the 35 deg step of the
    nominal and the worst corner three-mode arm (theta, y(l), tau), for every controller verified."""
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(2, 2, figsize=(10, 7))
        ax = axes[0, 0]
        for i, (name, c) in enumerate(mu.groupby("design", sort=True)):
            ax.loglog(c["omega"], c["rp_mu"], "-", color=f"C{i}", label=f"{name}: RP")
            ax.loglog(c["omega"], c["np_mu"], "--", color=f"C{i}", lw=0.8, label=f"{name}: NP")
            ax.loglog(c["omega"], c["rs_mu"], ":", color=f"C{i}", lw=1.2, label=f"{name}: RS")
        ax.axhline(1.0, color="k", lw=0.6)
        ax.set_xlabel("frequency [rad/s]")
        ax.set_ylabel("mu upper bound")
        ax.legend(fontsize=6)
        panels = ((axes[0, 1], "theta", "theta [deg]", 180 / np.pi), (axes[1, 0], "y_tip", "y(l) [m]", 1.0),
                  (axes[1, 1], "tau", "tau [N m]", 1.0))
        designs = sorted(responses["design"].unique())
        styles = {"nominal": "-", "worst corner": "--", "worst stable corner": ":"}
        skipped = []
        for ax, col, label, scale in panels:
            for i, name in enumerate(designs):
                for plant, style in styles.items():
                    c = responses[(responses["design"] == name) & (responses["plant"] == plant)]
                    if not len(c):
                        continue
                    stable = bool(np.all(c["stable"].astype(str).str.lower() == "true"))
                    if not stable and (not np.all(np.isfinite(c["theta"])) or np.max(np.abs(c["theta"])) > 10.0):
                        if col == "theta":
                            skipped.append(f"{name} {plant}")
                        continue                       # diverges: not drawn (the summary says so)
                    tag = "" if stable else " (unstable)"
                    ax.plot(c["t"], scale * c[col], style, color=f"C{i}", lw=1.0, label=f"{name}, {plant}{tag}")
            ax.set_xlabel("time [s]")
            ax.set_ylabel(label)
        if skipped:
            axes[0, 1].set_title(wrap("unstable and diverging, not drawn: " + ", ".join(skipped), 70), fontsize=6)
        axes[0, 1].legend(fontsize=6)
        fig.suptitle(wrap(caption, 110), fontsize=9)
        fig.tight_layout()
    return fig
