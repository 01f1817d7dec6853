#!/usr/bin/env bash
# System packages: a Chromium for the browser test (Playwright downloads no browser of its own), Node.js
# for actionlint (its npm build; the PyPI wheel fetches its binary from github.com at build time), and a
# single-node SLURM cluster for the SLURM test (if it cannot start, that test skips with the reason).
. "$(dirname "$0")/../env.sh"
export DEBIAN_FRONTEND=noninteractive
need=()
command -v chromium >/dev/null 2>&1 || command -v google-chrome >/dev/null 2>&1 || need+=(chromium)
command -v node >/dev/null 2>&1 || need+=(nodejs)
command -v npm >/dev/null 2>&1 || need+=(npm)
if [ ${#need[@]} -gt 0 ]; then
  $SUDO apt-get update -qq && $SUDO apt-get install -y -qq "${need[@]}" >/dev/null
fi
$SUDO bash tools/slurm-up.sh || echo "SLURM is not available here: tests/test_slurm.py will skip"
