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

#: Axis labels shared by the figures (units as the paper uses them; ``[-]`` where the quantity is a ratio or
#: the paper defines no unit, e.g. the generalized coordinates Q_i that the literal loop's controller measures).
FREQUENCY = r"frequency $\omega$ [rad/s]"
TIME = "time t [s]"
ANGLE = r"rotational angle $\theta$ [deg]"
TIP = "tip deflection y(l) [m]"
TORQUE = r"motor torque $\tau$ [N m]"
#: Prefix of the line that says on a figure where it differs from the paper's printed caption.
DIFFERS = "Differs from the paper's caption: "
#: Fig. 6's caption: "2^6 perturbed plants".
PAPER_CORNER_PLANTS = 2 ** 6


def differs(*items, width=110):
    """The line naming where a figure differs from its printed caption ("" when nothing differs)."""
    items = [i for i in items if i]
    return ("\n" + wrap(DIFFERS + "; ".join(items), width)) if items else ""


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
        counts = set()
        for ax, entry in zip(axes.ravel(), ("G11", "G12", "G21", "G22")):
            cols = [c for c in curves.columns if c.endswith("_" + entry)]
            counts.add(len(cols))
            for c in cols:
                ax.loglog(w, np.clip(curves[c].to_numpy(), 1e-6, 1e6), color="0.45", lw=0.5, alpha=0.6)
            ax.loglog(w, curves["W_m"], color="C3", lw=2, ls="--", label="|W_m| (Eq. 38)")
            ax.set_title(f"{entry}: {len(cols)} corner plants", fontsize=9)
            ax.set_ylim(1e-3, 1e5)
            ax.set_xlabel(FREQUENCY)
            ax.set_ylabel(f"$|G_{{p,{entry[1:]}}} / G_{{{entry[1:]}}} - 1|$ [-]")
            ax.tick_params(labelbottom=True, labelleft=True)     # every panel labelled: its ticks too
        axes[0, 0].legend(loc="upper right")
        fig.suptitle(wrap(caption) + differs(
            f"{'/'.join(map(str, sorted(counts)))} corner plants, not 2^6 = {PAPER_CORNER_PLANTS}"
            if counts != {PAPER_CORNER_PLANTS} else "", "also drawn: |W_m| of Eq. 38 (red, dashed)"), fontsize=10)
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
        ax.set_xlabel(FREQUENCY)
        ax.set_ylabel(r"$l_1(\omega)$: max relative error over the corner plants [-]")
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
                ax.set_xlabel("Re s [1/s]")
                if row == 1:
                    ax.set_xlim(-0.05, 0.02)
                    ax.set_title(f"({'ab'[col]}) zoom next to the imaginary axis", fontsize=9)
                else:
                    ax.set_title(f"({'ab'[col]}) K_{pair} G*_{pair}, max Re at k = 1: "
                                 f"{unit['real'].max():.3g}", fontsize=9)
                ax.set_ylabel("Im s [rad/s]")
            axes[0, col].legend(loc="upper left", fontsize=8)
        fig.suptitle(wrap(caption) + differs("added: the poles at k = 1 (x) and the bottom row, a zoom next to the "
                                             "imaginary axis"), fontsize=10)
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
        ax.set_xlabel(FREQUENCY)
        ax.set_ylabel(r"$\mu$ (NP: $\bar\sigma(W_p S)$) [-]")
        ax.legend(fontsize=7, loc="lower left")
        ax.set_title(wrap(caption, 90) + differs("also drawn: the lower bounds of RS and RP (thin) and the "
                                                 "controller-independent limit (grey)", width=90), fontsize=9)
        fig.tight_layout()
    return fig


def ks_figure(curves, caption=""):
    """Replicated Fig. 13: sigma-bar(K-hat S) over frequency with the bound 1."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(8, 4.2))
        ax.loglog(curves["omega"], curves["ks"], color="C0", label="sigma-bar(K-hat S)")
        ax.axhline(1.0, color="C3", lw=0.8, label="1 (Fig. 13's bound)")
        ax.set_xlabel(FREQUENCY)
        ax.set_ylabel(r"$\bar\sigma(\hat K S)$ = $\mu$ of one full complex block [-]")
        ax.legend(fontsize=8)
        ax.set_title(wrap(caption, 90), fontsize=9)
        fig.tight_layout()
    return fig


#: Line styles of the time figures by the paper's words: "solid line", "dashed line", "circles" (open circles on
#: a thin line of the same colour, so that an oscillating response stays readable between the circles).
LINE = {"solid": {"ls": "-"}, "dashed": {"ls": "--"}, "dotted": {"ls": ":"},
        "circles": {"ls": "-", "lw": 0.5, "marker": "o", "mfc": "none", "ms": 3.5, "mew": 0.8}}


def time_figure(curves, columns, labels, ylabel, caption="", scale=1.0, styles=None, missing=None):
    """Time responses (replicated Figs. 7, 11, 12, 14, 16-18) on a symmetric-log axis, so that
    diverging (unstable) responses stay readable.

    Parameters
    ----------
    styles : list of str, optional
        Keys of :data:`LINE`, one per column, as the caption prints them (default: solid, dashed, dotted).
    missing : dict, optional
        Label -> why that column may have no finite value. A curve with none is not drawn and the figure
        says so, with this reason or "no finite values" (the caption's number of curves is then not met).
    """
    styles = styles or ["solid", "dashed", "dotted"][:len(columns)]
    missing = missing or {}
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(8, 4.2))
        t = curves["t"].to_numpy()
        absent = []
        for k, (col, lab, style) in enumerate(zip(columns, labels, styles)):
            y = scale * curves[col].to_numpy(dtype=float)
            if not np.isfinite(y).any():
                absent.append(lab)
                continue
            kw = dict(LINE[style])
            if "marker" in kw:
                kw["markevery"] = max(1, len(t) // 150)
            ax.plot(t, y, color=f"C{k}", label=lab, **kw)
        ax.set_yscale("symlog", linthresh=1e-3 if scale == 1.0 else 1.0)
        ax.set_xlabel(TIME)
        ax.set_ylabel(ylabel)
        if len(absent) < len(columns):
            ax.legend(fontsize=8)
        grows = [lab for col, lab in zip(columns, labels) if lab not in absent and _diverges(curves["t"], curves[col])]
        ax.set_title(wrap(caption, 90) + differs(*(f"no {lab} curve ({missing.get(lab, 'no finite values')})"
                                                   for lab in absent),
                                                 *(f"the {lab} response diverges (unstable closed loop)"
                                                   for lab in grows), width=90), fontsize=9)
        fig.tight_layout()
    return fig


def _diverges(t, y):
    """Whether a simulated response grows without bound: its largest magnitude in the last tenth of the horizon
    exceeds 100 times that in the first tenth (a settling or oscillating response does not)."""
    t, y = np.asarray(t, dtype=float), np.abs(np.asarray(y, dtype=float))
    if not np.isfinite(y).all():
        return True
    n = max(1, len(t) // 10)
    return bool(y[-n:].max() > 100 * max(y[:n].max(), 1e-12))


#: Fig. 15 draws no magnitude below this fraction of the largest |K_ij| of our controllers: entries that small
#: are set by rounding (the realization's entries are known to about cond * eps relative to its norm, and the
#: off-diagonal entries of the DK controller sit at 1e-7 to 1e-9 of it), and they changed with the BLAS kernel.
BODE_FLOOR = 1e-6


def controller_order(table):
    """The order (number of states) of a controller stored by :func:`replication.tables.state_space_table`,
    from its ``shape_A`` row; None for an empty table (no controller)."""
    shape = table[table["matrix"] == "shape_A"] if len(table) else table
    return int(shape["row"].iloc[0]) if len(shape) else None


def bode_figure(bode, caption="", order=None, paper_order=None):
    """Replicated Fig. 15: |K_ij| of the full-order and the reduced 2nd-order controller,
    with Eq. 40 for comparison; one magnitude axis for all four entries, from :data:`BODE_FLOOR` times the
    largest magnitude of our controllers (below it: the grey band, numerically zero) to above every curve.

    Parameters
    ----------
    order : int, optional
        The order of the full-order controller the table was computed from (:func:`controller_order` of the
        synthesis stage's ``controller`` table), named on the figure.
    paper_order : str, optional
        The caption's order as printed (registry ``dk.order``); when ours differs, the figure says so.
    """
    mags = bode[["full", "reduced"]].to_numpy(dtype=float)
    top = float(np.nanmax(mags)) if np.isfinite(mags).any() else 1.0
    floor = BODE_FLOOR * top
    e40 = bode["eq40"].to_numpy(dtype=float)
    ceiling = 10 * max(top, float(np.nanmax(e40)) if np.isfinite(e40).any() else top)
    full = "full order" if order is None else f"full, order {order}"
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(2, 2, figsize=(9, 6.5), sharex=True)
        for ax, entry, tag in zip(axes.ravel(), ("K11", "K12", "K21", "K22"), "abcd"):
            sel = bode[bode["entry"] == entry]
            ax.loglog(sel["omega"], np.maximum(sel["full"], floor), "-", label=f"{full} (ours)")
            ax.loglog(sel["omega"], np.maximum(sel["reduced"], floor), "--", label="reduced, 2nd order (ours)")
            ax.loglog(sel["omega"], sel["eq40"], ":", color="k", label="Eq. 40")
            ax.axhspan(floor / 10, floor, color="0.85", lw=0)
            ax.set_ylim(floor / 10, ceiling)
            ax.set_title(f"({tag}) {entry}", fontsize=9)
            ax.set_xlabel(FREQUENCY)
            ax.set_ylabel(f"$|K_{{{entry[1:]}}}(j\\omega)|$ [-]")
            ax.tick_params(labelbottom=True)                     # every panel labelled: its ticks too
        axes[0, 1].text(0.02, 0.02, f"grey: below {BODE_FLOOR:g} of the largest |K_ij| (rounding level)",
                        transform=axes[0, 1].transAxes, fontsize=7)
        axes[0, 0].legend(fontsize=7)
        if order is None:
            ours = "the order of our full controller is not in the data"
        elif paper_order is not None and str(order) != str(paper_order):
            ours = f"our full-order controller has order {order}, not {paper_order}"
        else:
            ours = ""
        fig.suptitle(wrap(caption) + differs(ours, "magnitudes only (no phase)",
                                             "dotted: Eq. 40, the paper's printed reduced controller"), fontsize=10)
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
        ax.set_xlabel(FREQUENCY)
        ax.set_ylabel(r"$\mu$ upper bound [-]")
        ax.legend(fontsize=6)
        panels = ((axes[0, 1], "theta", ANGLE, 180 / np.pi), (axes[1, 0], "y_tip", TIP, 1.0),
                  (axes[1, 1], "tau", TORQUE, 1.0))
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
            ax.set_xlabel(TIME)
            ax.set_ylabel(label)
        if skipped:
            axes[0, 1].set_title(wrap("unstable and diverging, not drawn: " + ", ".join(skipped), 70), fontsize=6)
        axes[0, 1].legend(fontsize=6)
        fig.suptitle(wrap(caption, 110), fontsize=9)
        fig.tight_layout()
    return fig
