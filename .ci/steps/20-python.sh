#!/usr/bin/env bash
# A fresh virtual environment with the package and its test extras; actionlint (npm) beside it.
. "$(dirname "$0")/../env.sh"
python3 -m venv .venv-ci
# shellcheck disable=SC1091
. .venv-ci/bin/activate
python -m pip install --quiet --upgrade pip
pip install --quiet -e '.[test]'
npm install --silent --no-audit --no-fund --prefix .ci-tools actionlint@2.0.6
