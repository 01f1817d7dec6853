"""Analyses of controllers on the arm: published controllers, loop readings, interconnections
(Figs. 3-4), root loci, frequency data of closed loops (``frequency``), time responses, PID and the
Monte Carlo draw. Stages compose these; they define no mathematics of their own that others import."""
