# Sourced by every step of .ci/steps: the CI virtual environment (made by 20-python.sh) and the
# environment the steps share. GitHub Actions starts a new shell for each step; .ci/run runs them in turn.
# shellcheck shell=bash
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
if [ -f .venv-ci/bin/activate ]; then
  # shellcheck disable=SC1091
  . .venv-ci/bin/activate
fi
# the workflow-file test must run actionlint here instead of skipping when it is missing
export REPLICATION_REQUIRE_ACTIONLINT=1
export ACTIONLINT_NODE_MODULES="$PWD/.ci-tools/node_modules"
mkdir -p artifacts
# root in a container; a sudoer on a GitHub runner
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO=sudo
export SUDO
