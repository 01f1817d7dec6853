#!/usr/bin/env bash
# Gate: the figures of the fast configuration, regenerated in artifacts/fast/, against the committed
# fast-figure baseline (hash library, then RMS; differing figures in artifacts/fast/artifacts/figure-diffs/).
. "$(dirname "$0")/../env.sh"
repo=$PWD
mkdir -p artifacts/fast
cd artifacts/fast
replicate --configfile "$repo/config/fast.yaml" > replicate.log 2>&1 || { tail -40 replicate.log; exit 1; }
replicate figures --baseline "$repo/tests/baseline/figures/fast"
