"""Analyses of controllers on the arm: published controllers, loop readings, interconnections
(Figs. 3-4), root loci, frequency data of closed loops, time responses, PID and the Monte Carlo draw."""
