#!/usr/bin/env bash
# Runs every fuzz target of a fuzzing build tree for a bounded time (CI and
# ./dev.sh fuzz).  Each target starts from its kept corpus
# (tests/fuzz/corpus/<target>/, never written) and keeps what it finds in
# BUILD_DIR/fuzz-corpus/<target>/; a crash leaves its input in
# BUILD_DIR/fuzz-artifacts/<target>/ and fails the run.
#
#   tests/fuzz/run_fuzzers.sh BUILD_DIR [SECONDS_EACH [CORPUS_ROOT [RUNS_EACH]]]
#     SECONDS_EACH  default 45
#     CORPUS_ROOT   corpus (the parsers, default) or corpus_solves (the whole
#                   solves: build them with --target wtim_fuzzers_solves)
#     RUNS_EACH     stop a target after this many executions (default: time only)
# WTIM_FUZZ_ONLY="a b" runs only the named targets of the root (to run two
# long targets side by side, one per core).
# The campaign of the README: 10^6 executions or 1 h per target, whichever
# comes first, the whole-fit target capped at 32 rows (fit_targets.cpp):
#   tests/fuzz/run_fuzzers.sh build-fuzz 3600 corpus 1000000
#   tests/fuzz/run_fuzzers.sh build-fuzz 3600 corpus_solves 1000000
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "${1:?usage: run_fuzzers.sh BUILD_DIR [SECONDS_EACH [CORPUS_ROOT [RUNS_EACH]]]}" && pwd)
seconds=${2:-45}
root=${3:-corpus}
runs=${4:-}
[[ -d "$here/$root" ]] || { echo "run_fuzzers: no corpus root $here/$root" >&2; exit 64; }
run_limit=()
[[ -n "$runs" ]] && run_limit=(-runs="$runs")
[[ "$seconds" =~ ^[0-9]+$ && "$seconds" -gt 0 ]] || { echo "run_fuzzers: SECONDS_EACH '$seconds' is not a positive whole number" >&2; exit 64; }
# One slow input is a finding too.  libFuzzer's timeout is wall-clock time:
# a campaign that shares the machine may raise it (WTIM_FUZZ_INPUT_TIMEOUT_S),
# and says so, since a starved process hits it with no slow input at all.
readonly PER_INPUT_TIMEOUT_S=${WTIM_FUZZ_INPUT_TIMEOUT_S:-10}
readonly RSS_LIMIT_MB=2048

failed=()
total_execs=0
for kept in "$here/$root"/*/; do
  target=$(basename "$kept")
  if [[ -n "${WTIM_FUZZ_ONLY:-}" && " $WTIM_FUZZ_ONLY " != *" $target "* ]]; then continue; fi
  exe="$build/bin/fuzz_$target"
  if [[ ! -x "$exe" ]]; then
    echo "run_fuzzers: corpus/$target has no fuzzer $exe (add it to WTIM_FUZZ_TARGETS)" >&2
    failed+=("$target(missing)")
    continue
  fi
  work="$build/fuzz-corpus/$target"
  artifacts="$build/fuzz-artifacts/$target"
  mkdir -p "$work" "$artifacts"
  dict=()
  [[ -f "$here/dict/$target.dict" ]] && dict=(-dict="$here/dict/$target.dict")
  log="$artifacts/fuzz.log"
  echo "== fuzz_$target for ${seconds} s"
  status=0
  "$exe" -max_total_time="$seconds" -timeout="$PER_INPUT_TIMEOUT_S" -rss_limit_mb="$RSS_LIMIT_MB" \
    -artifact_prefix="$artifacts/" -print_final_stats=1 "${run_limit[@]}" "${dict[@]}" "$work" "$kept" >"$log" 2>&1 || status=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  total_execs=$((total_execs + ${execs:-0}))
  if ((status != 0)); then
    failed+=("$target")
    echo "run_fuzzers: fuzz_$target FAILED (exit $status); its log: $log" >&2
    grep -E "ERROR|runtime error|broken promise|Test unit written" "$log" | head -n 8 >&2 || true
    echo "run_fuzzers: fix it, then keep the input: cp $artifacts/<crash-file> tests/fuzz/corpus/$target/regression-<what>.bin" >&2
  else
    echo "   ${execs:-?} executions, $(ls "$work" | wc -l) inputs in $work"
  fi
done
echo "run_fuzzers: $(ls -d "$here/$root"/*/ | wc -l) targets, ${seconds} s each, ${total_execs} executions, ${#failed[@]} failed ${failed[*]:-}"
((${#failed[@]} == 0))
