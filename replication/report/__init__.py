"""The HTML report, the replicated figures and the figure regression baseline."""
