#!/usr/bin/env bash
# The README's test command: engine, model, stage and claims tests and one fast-configuration run.
. "$(dirname "$0")/../env.sh"
pytest
