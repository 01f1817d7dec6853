#!/usr/bin/env bash
# Gate: the full replication moves nothing against the committed baseline (tests/baseline/claims.json;
# no status change in either direction, no value beyond its printed digits).
. "$(dirname "$0")/../env.sh"
replicate diff --baseline > artifacts/diff-baseline.txt 2>&1 || { tail -40 artifacts/diff-baseline.txt; exit 1; }
tail -3 artifacts/diff-baseline.txt
