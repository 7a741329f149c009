#!/usr/bin/env bash
# Runs the libFuzzer targets of tests/c (docs/ROBUSTNESS.md, part 7).
#
#   scripts/run-fuzz.sh [SECONDS] [TARGET...]
#
# SECONDS per target (default 30: the CI smoke run; use 600 or more for a real
# campaign); TARGET among fuzz_state fuzz_calls (default both). The targets are
# built with clang into $FUZZ_BUILD (default build-fuzz) when missing or stale:
#   cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DATTITUDE_SANITIZE=ON \
#         -DATTITUDE_TESTS=ON -DATTITUDE_FUZZ=ON -DFMU_OUTPUT_DIR=build-fuzz/fmus
# Needs: clang and libclang-rt-14-dev (Debian 12), python3 with fmpy (for the
# FMI headers at configure time; $PYTHON, default .venv/bin/python or python3).
#
# Each target starts from the seeds in tests/c/corpus/<target>/ (read only;
# new inputs go to a scratch copy) and runs with ASan + UBSan; a crash, a leak,
# an invariant violation (abort) or a timeout (> 10 s for one input) fails the
# run, and the reproducer is kept in $FUZZ_ARTIFACTS (default
# build-fuzz/artifacts). Replay one with: build-fuzz/tests/c/<target> <file>.
# With FUZZ_MERGE=1 the inputs that add coverage are merged back into
# tests/c/corpus/<target>/ (keep the corpus small: review before committing).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SECONDS_PER_TARGET="${1:-30}"
shift || true
TARGETS=("$@")
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=(fuzz_state fuzz_calls)
BUILD="${FUZZ_BUILD:-$ROOT/build-fuzz}"
ARTIFACTS="${FUZZ_ARTIFACTS:-$BUILD/artifacts}"
if [ -z "${PYTHON:-}" ]; then
    if [ -x "$ROOT/.venv/bin/python" ]; then PYTHON="$ROOT/.venv/bin/python"; else PYTHON=python3; fi
fi

log() { printf '[run-fuzz] %s\n' "$*"; }

command -v clang >/dev/null || { log "clang is not installed (apt-get install clang libclang-rt-14-dev)"; exit 2; }
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
    cmake -S "$ROOT" -B "$BUILD" -DCMAKE_C_COMPILER=clang -DPython3_EXECUTABLE="$PYTHON" \
          -DATTITUDE_SANITIZE=ON -DATTITUDE_TESTS=ON -DATTITUDE_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
          -DATTITUDE_WIN64=OFF -DATTITUDE_AARCH64=OFF -DFMU_OUTPUT_DIR="$BUILD/fmus" >/dev/null
fi
cmake --build "$BUILD" -j"${FUZZ_BUILD_JOBS:-2}" --target "${TARGETS[@]}" >/dev/null

mkdir -p "$ARTIFACTS"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:allocator_may_return_null=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
status=0
for target in "${TARGETS[@]}"; do
    seeds="$ROOT/tests/c/corpus/$target"
    scratch="$(mktemp -d "${TMPDIR:-/tmp}/$target-corpus.XXXXXX")"
    [ -d "$seeds" ] && cp -r "$seeds/." "$scratch/"
    log "$target: $SECONDS_PER_TARGET s from $(ls "$scratch" | wc -l) seeds"
    set +e
    "$BUILD/tests/c/$target" -max_total_time="$SECONDS_PER_TARGET" -timeout=10 -rss_limit_mb=2048 \
        -max_len=4096 -print_final_stats=1 -artifact_prefix="$ARTIFACTS/$target-" "$scratch" \
        >"$ARTIFACTS/$target.log" 2>&1
    rc=$?
    set -e
    runs="$(grep -Eo 'stat::number_of_executed_units: *[0-9]+' "$ARTIFACTS/$target.log" | grep -Eo '[0-9]+$' || echo '?')"
    cov="$(grep -E '^#[0-9]+.*(DONE|pulse|NEW|REDUCE)' "$ARTIFACTS/$target.log" | tail -1 | grep -Eo 'cov: [0-9]+ ft: [0-9]+' || true)"
    if [ $rc -ne 0 ]; then
        log "$target: FAILED (exit $rc) after $runs executions; see $ARTIFACTS/$target.log"
        grep -E 'ERROR|SUMMARY|invariant|Test unit written' "$ARTIFACTS/$target.log" | head -20 || true
        status=1
    else
        log "$target: OK, $runs executions in $SECONDS_PER_TARGET s, $cov, 0 crashes"
    fi
    if [ "${FUZZ_MERGE:-0}" = "1" ] && [ $rc -eq 0 ]; then
        mkdir -p "$seeds"
        "$BUILD/tests/c/$target" -merge=1 -max_len=4096 "$seeds" "$scratch" >>"$ARTIFACTS/$target.log" 2>&1
        log "$target: merged into $seeds ($(ls "$seeds" | wc -l) inputs)"
    fi
    rm -rf "$scratch"
done
exit $status
