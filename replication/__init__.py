"""Replication of a mu-synthesis controller for a flexible robotic manipulator.

The paper (``../shared/paper/000_7f930853d53cd0cb.txt``) models a single-link
manipulator as a rotating Euler-Bernoulli beam with a tip payload. This package
recomputes its quantities and compares them with the printed ones:

- :mod:`replication.model` — the arm: beam data, modal model (Eqs. 4-17), plant
  (Eqs. 18-20, 41, 37), weights (Eqs. 38-39), relative errors (Fig. 6);
- :mod:`replication.analysis` — controllers on the arm: the published controllers
  (Eqs. 40, 42-44), loop readings, interconnections, root loci, frequency data,
  time responses, PID and the Monte Carlo draw;
- :mod:`replication.claims` — the registry of printed values, the status rule,
  readings, claim evaluation and ``replicate diff``;
- :mod:`replication.report` — the HTML report and the figures;
- :mod:`replication.stages` — one ``compute`` per workflow stage (no file I/O);
- :mod:`replication.robust` — the robust-control engine (mu, H-infinity, DK-iteration).

The package never imports snakemake; the workflow in ``workflow/`` calls it.
"""

__version__ = "0.1.0"
