#!/usr/bin/env bash
# Gate: kernel independence. The full replication of step 50 (the machine's default OpenBLAS kernel)
# against one from scratch under PRESCOTT (every x86-64 CPU runs it); any `replicate diff` change between
# the two (a status, a verdict, a value beyond its printed digits) fails. Runs and diffs: artifacts/kernels/.
. "$(dirname "$0")/../env.sh"
KERNEL_CHECK_DEFAULT=results bash tools/kernel-check.sh PRESCOTT
