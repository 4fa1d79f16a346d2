#!/usr/bin/env bash
# Runs the libFuzzer targets longer than the test suite does. Usage:
#   bash scripts/fuzz.sh [SECONDS_PER_TARGET (600)] [BUILD_DIR (build-fuzz)] [TARGET...]
#   FUZZ_RUNS=10000000 bash scripts/fuzz.sh   (a number of inputs per target instead of a time)
#   FUZZ_TIMEOUT=S: an input running S wall-clock seconds is a hang (default 10). A fuzzer run
#   at low priority beside builds is starved for seconds at a time (at nice 19 beside an LTO
#   build three targets "timed out" on inputs that take 0.15 s): give it 120 there; inputs over
#   10 s are still written as <target>-slow-unit-* to be run again.
#   FUZZ_CHUNK=M (with FUZZ_RUNS): the N inputs in runs of M on the same corpus, each finished
#   run recorded in BUILD_DIR/tests/fuzz/<target>.ledger with the fuzzer binary's SHA-256, so
#   that a run stopped (the machine shut down) goes on where it stopped: only the finished runs
#   of this very binary count, and a rebuilt one (any change to the code it links) starts at 0.
#   FUZZ_NO_BUILD=1: the binaries in BUILD_DIR as they are (a long run of one commit's code
#   going on after the sources moved on).
# Targets: config, mavlink, path, campaign, sitl (default all). Crashes are written to
# BUILD_DIR/tests/fuzz/<target>-crash-*; new inputs to BUILD_DIR/tests/fuzz/<target>_corpus.
# Each target's last line says how many inputs it ran ("Done N runs in S second(s)").
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET="${1:-600}"
BUILD="${2:-build-fuzz}"
shift $(( $# < 2 ? $# : 2 ))
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=(config mavlink path campaign sitl)
if [ -z "${FUZZ_NO_BUILD:-}" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DFLATFLIGHT_BUILD_FUZZERS=ON -DFLATFLIGHT_BUILD_PYTHON=OFF -DFLATFLIGHT_BUILD_BENCHMARKS=OFF \
    -DFLATFLIGHT_BUILD_TESTS=OFF -DFLATFLIGHT_FUZZ_SECONDS="$SECONDS_PER_TARGET" >/dev/null
  cmake --build "$BUILD" -j "$(nproc)" --target "${TARGETS[@]/%/_fuzzer}"
fi
F="$BUILD/tests/fuzz"
# ASan still checks every access; these only skip recording each allocation's stack and filling
# new blocks with a pattern, which took about a third of each input's time (path: 4,950 -> 7,290
# inputs/s). A report then names the faulting access's stack but not the allocation's.
export ASAN_OPTIONS="${ASAN_OPTIONS:-malloc_context_size=0:max_malloc_fill_size=0}"
if [ -n "${FUZZ_RUNS:-}" ]; then LIMIT=(-runs="$FUZZ_RUNS"); else LIMIT=(-max_total_time="$SECONDS_PER_TARGET"); fi
for t in "${TARGETS[@]}"; do
  seeds=()
  case "$t" in
    config) seeds=(tests/fuzz/corpus); max_len=4096 ;;
    mavlink) max_len=2048 ;;
    *) [ -d "tests/fuzz/corpus_$t" ] && seeds=("tests/fuzz/corpus_$t"); max_len=4096 ;;
  esac
  mkdir -p "$F/${t}_corpus"
  echo "== ${t}_fuzzer"
  run() {  # one libFuzzer run; its log in $F/$t.log
    local rc=0
    "$F/${t}_fuzzer" "$@" -rss_limit_mb=2048 -max_len="$max_len" \
      -timeout="${FUZZ_TIMEOUT:-10}" -report_slow_units=10 \
      -print_final_stats=1 -artifact_prefix="$F/$t-" "$F/${t}_corpus" "${seeds[@]}" \
      >"$F/$t.log" 2>&1 || rc=$?
    grep -E "^Done|stat::number_of_executed_units|ERROR|SUMMARY|Test unit written" "$F/$t.log" || true
    [ "$rc" -eq 0 ] || { echo "${t}_fuzzer failed (exit $rc): $F/$t.log" >&2; exit 1; }
  }
  if [ -z "${FUZZ_CHUNK:-}" ]; then run "${LIMIT[@]}"; continue; fi
  [ -n "${FUZZ_RUNS:-}" ] || { echo "FUZZ_CHUNK needs FUZZ_RUNS" >&2; exit 2; }
  binary=$(sha256sum "$F/${t}_fuzzer" | cut -c1-64)
  ledger="$F/$t.ledger"
  touch "$ledger"
  while :; do
    done_runs=$(awk -v b="$binary" '$1 == b { n += $2 } END { print n + 0 }' "$ledger")
    [ "$done_runs" -lt "$FUZZ_RUNS" ] || break
    chunk=$(( FUZZ_RUNS - done_runs < FUZZ_CHUNK ? FUZZ_RUNS - done_runs : FUZZ_CHUNK ))
    echo "   $done_runs of $FUZZ_RUNS inputs done; $chunk more"
    run -runs="$chunk"
    ran=$(sed -n 's/^Done \([0-9]*\) runs in \([0-9]*\) second.*/\1 \2/p' "$F/$t.log")
    [ -n "$ran" ] || { echo "${t}_fuzzer: no \"Done\" line in $F/$t.log" >&2; exit 1; }
    echo "$binary $ran $(date -u +%Y-%m-%dT%H:%M:%SZ)" >>"$ledger"
  done
  awk -v b="$binary" '$1 == b { n += $2; s += $3; k++ } END {
    printf "   %d inputs in %d runs, %d s, this binary (%s...): 0 crashes\n", n, k, s, substr(b, 1, 12) }' "$ledger"
done
