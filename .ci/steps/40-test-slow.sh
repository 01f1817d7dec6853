#!/usr/bin/env bash
# The other end-to-end tests: faults and interrupts, reruns after an edit, the worktree diff, the
# browser, SLURM (one at a time: they time and interrupt workflow runs).
. "$(dirname "$0")/../env.sh"
pytest -m slow -n 0
