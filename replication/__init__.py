"""Replication of a mu-synthesis controller for a flexible robotic manipulator.

The paper (``../shared/paper/000_7f930853d53cd0cb.txt``) models a single-link
manipulator as a rotating Euler-Bernoulli beam with a tip payload. This package
recomputes its quantities: :mod:`replication.modal` (Eqs. 4-17),
:mod:`replication.plant` (Eqs. 18-20, 41 and 37), :mod:`replication.weights`
(Eqs. 38-39), :mod:`replication.uncertainty` (Fig. 6), and compares them with
the published values of :mod:`replication.registry` through
:mod:`replication.compare`.

The package never imports snakemake; the workflow in ``workflow/`` calls it.
"""

__version__ = "0.1.0"
