"""Monte Carlo over the uncertainty box of Eq. 37: seeded plants, one chunk at a time."""

import numpy as np

from ..model.plant import PlantParameters


def draw_plants(nominal, box, n, seed, chunk, n_chunks):
    """Plants ``chunk`` of ``n_chunks`` from ``n`` seeded uniform draws of the box.

    Every beta_i, eta_i, omega_i is drawn independently and uniformly from
    [(1 - box) chi, (1 + box) chi]. The draws are made for all ``n`` plants from one
    generator and split into contiguous chunks, so the union of the chunks does not
    depend on how many there are.

    Returns
    -------
    list of (int, PlantParameters)
        (global index, plant).
    """
    if not 0 <= chunk < n_chunks:
        raise ValueError(f"chunk: expected 0 <= chunk < {n_chunks}, got {chunk}")
    rng = np.random.default_rng(seed)
    f = rng.uniform(1 - box, 1 + box, size=(n, 3, nominal.n_modes))
    edges = np.linspace(0, n, n_chunks + 1).astype(int)
    out = []
    for k in range(edges[chunk], edges[chunk + 1]):
        out.append((k, PlantParameters(nominal.beta * f[k, 0], nominal.eta * f[k, 1], nominal.omega * f[k, 2],
                                       zeta=nominal.zeta, label=f"mc{k}")))
    return out
