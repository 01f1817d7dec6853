# The replication's CI, to drop into a repository of your own: the same steps as .ci/run (the scripts of
# .ci/steps/, one GitHub step each, in the same order; tests/test_ci_workflow.py checks that the two agree
# and lints this file with actionlint). The report, the figures and every diff are uploaded as the
# artifact "replication", also when a gate fails.
name: replicate

on:
  push:
    branches: [main]
  pull_request:
  workflow_dispatch:

permissions:
  contents: read

jobs:
  replicate:
    runs-on: ubuntu-latest
    timeout-minutes: 120
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: System packages (Chromium, Node.js, SLURM)
        run: bash .ci/steps/10-system.sh
      - name: Python environment and actionlint
        run: bash .ci/steps/20-python.sh
      - name: Tests (the README's test command)
        run: bash .ci/steps/30-test.sh
      - name: End-to-end tests (pytest -m slow)
        run: bash .ci/steps/40-test-slow.sh
      - name: Full replication
        run: bash .ci/steps/50-replicate.sh
      - name: Gate - replicate diff --baseline
        run: bash .ci/steps/60-diff-baseline.sh
      - name: Gate - figure regression (fast configuration)
        run: bash .ci/steps/70-figures.sh
      - name: Gate - two OpenBLAS kernels
        run: bash .ci/steps/80-kernel-check.sh
      - name: Upload report, figures and diffs
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: replication
          path: |
            report/
            figures/
            artifacts/
          if-no-files-found: warn
