#!/usr/bin/env bash
# The full replication from scratch (results/, figures/, report/index.html).
. "$(dirname "$0")/../env.sh"
replicate 2>&1 | tee artifacts/replicate.log
