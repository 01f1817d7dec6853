"""The arm: beam data, modal model (Eqs. 1-17), plant (Eqs. 18-20, 41, 37), weights (Eqs. 38-39) and
the relative errors of the uncertain plants (Fig. 6)."""
