"""Claims: the published-values registry, the status rule, readings, claim evaluation and diffs."""
