#!/usr/bin/env bash
# Cross-kernel check: the full replication under the BLAS kernel this machine picks by default and under
# each OpenBLAS kernel named on the command line (default: PRESCOTT, which every x86-64 CPU runs), each run
# from scratch, compared with `replicate diff` (strict rule: no status or verdict change, no value moved
# beyond its printed digits). Exit 1 on any change, 2 on bad input; the runs are kept in
# artifacts/kernels/<kernel>/ (results, the diff) for inspection.
#
#   bash tools/kernel-check.sh                  # default kernel against PRESCOTT
#   bash tools/kernel-check.sh Haswell SkylakeX # default against each of these
#   bash tools/kernel-check.sh default:1 Prescott:1   # KERNEL:THREADS (OPENBLAS_NUM_THREADS)
#   CONFIGFILE=config/fast.yaml bash tools/kernel-check.sh
#   KERNEL_CHECK_DEFAULT=results bash tools/kernel-check.sh   # a results folder already made from scratch
#                                                             # under the default kernel (CI: step 50)
#
# OpenBLAS reads OPENBLAS_CORETYPE when it loads; `python -m threadpoolctl -i numpy` shows which kernel runs.
# Users of MKL or Accelerate can run the same comparison between any two environments with
# `replicate diff RESULTS_A RESULTS_B`.
set -euo pipefail
cd "$(dirname "$0")/.."
kernels=("$@")
[ ${#kernels[@]} -eq 0 ] && kernels=(PRESCOTT)
config=()
[ -n "${CONFIGFILE:-}" ] && config=(--configfile "$CONFIGFILE")
out=artifacts/kernels
rm -rf "$out"
mkdir -p "$out"

run() {   # run NAME [ENV...]: a full replication from scratch, its results copied to $out/NAME
  local name=$1
  shift
  echo "kernel-check: full replication under ${name}" >&2
  env "$@" replicate "${config[@]}" -- --forceall > "$out/$name.log" 2>&1 || {
    echo "kernel-check: the run under ${name} failed; its log: $out/$name.log" >&2
    tail -20 "$out/$name.log" >&2
    exit 1
  }
  env "$@" python -m threadpoolctl -i numpy > "$out/$name.threadpoolctl.json" 2>/dev/null || true
  rm -rf "${out:?}/$name"
  cp -r results "$out/$name"
}

if [ -n "${KERNEL_CHECK_DEFAULT:-}" ]; then
  [ -f "$KERNEL_CHECK_DEFAULT/claims.csv" ] || {
    echo "kernel-check: KERNEL_CHECK_DEFAULT: expected a results folder with claims.csv, got ${KERNEL_CHECK_DEFAULT}" >&2
    exit 2
  }
  echo "kernel-check: the default kernel's run is ${KERNEL_CHECK_DEFAULT} (not rerun)" >&2
  cp -r "$KERNEL_CHECK_DEFAULT" "$out/default"
  python -m threadpoolctl -i numpy > "$out/default.threadpoolctl.json" 2>/dev/null || true
else
  run default
fi
status=0
for k in "${kernels[@]}"; do
  kernel=${k%%:*}
  envs=()
  [ "$kernel" != default ] && envs+=(OPENBLAS_CORETYPE="$kernel")
  [ "$k" != "$kernel" ] && envs+=(OPENBLAS_NUM_THREADS="${k#*:}")
  name=${k/:/-threads}
  run "$name" "${envs[@]}"
  if replicate diff "$out/default" "$out/$name" > "$out/diff-default-$name.txt" 2>&1; then
    echo "kernel-check: default and ${name}: $(tail -2 "$out/diff-default-$name.txt" | tr '\n' ' ')" >&2
  else
    rc=$?
    echo "kernel-check: default and ${name} differ (exit ${rc}):" >&2
    grep -E "\->|moved|changed" "$out/diff-default-$name.txt" | tail -40 >&2 || true
    status=1
  fi
done
# ./results and report/ are now those of the last kernel's run
exit $status
