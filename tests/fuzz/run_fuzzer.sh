#!/usr/bin/env bash
# Runs one fuzz target for a fixed time over its seeds; fails on any crash,
# leak, timeout or out-of-memory (libFuzzer exits non-zero and leaves the
# input as crash-*, leak-*, timeout-* or oom-* in RUN_DIR).
# Usage: run_fuzzer.sh FUZZER SEED_DIR DICT RUN_DIR SECONDS [libFuzzer flags...]
set -euo pipefail
fuzzer=$1 seeds=$2 dict=$3 run=$4 seconds=$5
shift 5
mkdir -p "$run/corpus"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}"
# -timeout: one input may take 30 s (a campaign loads its scenarios once per varied
# value; under ASan on a busy machine that took 10 s); -rss_limit_mb: a
# reader asked for gigabytes by a header fails here, not on a user's machine
exec "$fuzzer" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 -print_final_stats=1 \
  -dict="$dict" -artifact_prefix="$run/" "$@" "$run/corpus" "$seeds"
