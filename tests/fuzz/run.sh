#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan, in their own build folder) and runs each for a
# bounded time over its seed corpus and its regression inputs; fails on any crash, broken
# property, leak, timeout, out-of-memory or sanitizer report (docs/FUZZING.md).
#   tests/fuzz/run.sh                 every target, FUZZ_SECONDS each
#   tests/fuzz/run.sh scene tga       those targets only
# Environment: FUZZ_BUILD_DIR (build-fuzz), FUZZ_SECONDS (30), FUZZ_JOBS (targets at once: the
# cores), JOBS (build parallelism: the cores), CMAKE_ARGS (more CMake options, e.g. a
# -DCMAKE_CXX_COMPILER_LAUNCHER=ccache), FUZZ_KEEP_CORPUS=1 (grow the corpora of earlier runs
# instead of starting from the seeds).
# Written per run under the build folder: fuzz-corpus/<target>/ (what the run found),
# fuzz-artifacts/<target>-* (the input of any failure), fuzz-logs/<target>.log and
# fuzz-summary.md (executions, coverage and speed per target: the table of docs/FUZZING.md).
set -euo pipefail
cd "$(dirname "$0")/../.."
src=tests/fuzz
build="${FUZZ_BUILD_DIR:-build-fuzz}"
seconds="${FUZZ_SECONDS:-30}"
jobs="${FUZZ_JOBS:-$(nproc)}"
all_targets=(scene tga exr_plate exr_volume heightmap textures cache_entry cli)
targets=("${@:-${all_targets[@]}}")

# ---- the build: only the targets, the library instrumented with them
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ -DCLOUDS_BUILD_FUZZ=ON \
  -DCLOUDS_BUILD_TESTS=OFF -DCLOUDS_BUILD_BENCH=OFF -DCLOUDS_BUILD_APPS=OFF -DCLOUDS_BUILD_GPU_PORT=OFF \
  ${CMAKE_ARGS:-} >/dev/null
cmake --build "$build" -j"${JOBS:-$(nproc)}" --target "${targets[@]/#/fuzz_}"
echo "fuzz: built in ${SECONDS} s"

# ---- per target: the longest input (a few times its largest seed) and its dictionary
max_len() {
  case "$1" in
    scene | exr_plate) echo 8192 ;;
    cache_entry) echo 1024 ;;
    cli) echo 256 ;;
    *) echo 4096 ;;
  esac
}
dict() {
  case "$1" in
    scene) echo "-dict=$src/scene.dict" ;;
    exr_plate | exr_volume) echo "-dict=$src/exr.dict" ;;
    cli) echo "-dict=$src/cli.dict" ;;
  esac
}

mkdir -p "$build/fuzz-logs" "$build/fuzz-artifacts" "$build/fuzz-tmp"
run_one() {
  local t="$1" corpus="$build/fuzz-corpus/$1"
  [ "${FUZZ_KEEP_CORPUS:-0}" = 1 ] || rm -rf "$corpus"
  mkdir -p "$corpus"
  local extra=()
  [ -d "$src/regressions/$t" ] && extra+=("$src/regressions/$t")
  # -malloc_limit_mb: one allocation may take 256 MiB at most: far over what the readers' bound
  # (io_util.h) gives the longest input, and under any header's unchecked claim.
  # detect_leaks: a leak fails the run; UBSan's reports abort (-fno-sanitize-recover).
  TMPDIR="$build/fuzz-tmp" ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}" UBSAN_OPTIONS=print_stacktrace=1 \
    "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=256 \
    -max_len="$(max_len "$t")" $(dict "$t") -print_final_stats=1 -artifact_prefix="$build/fuzz-artifacts/$t-" \
    "$corpus" "$src/corpus/$t" "${extra[@]}" >"$build/fuzz-logs/$t.log" 2>&1
}

# ---- run, FUZZ_JOBS targets at a time
declare -A target_of status_of
failed=()
running=0
reap() {  # waits for one target's run to end and records how
  local pid rc=0
  wait -n -p pid || rc=$?
  local t="${target_of[$pid]}"
  if [ "$rc" -eq 0 ]; then status_of[$t]=ok; else status_of[$t]="FAILED ($rc)"; failed+=("$t"); fi
  running=$((running - 1))
}
for t in "${targets[@]}"; do
  [ "$running" -lt "$jobs" ] || reap
  run_one "$t" &
  target_of[$!]=$t
  running=$((running + 1))
done
while [ "$running" -gt 0 ]; do reap; done

# ---- the summary: libFuzzer's final line and stats per target
summary="$build/fuzz-summary.md"
{
  echo "| target | result | seconds | executions | exec/s | coverage (cov) | features (ft) | corpus | peak RSS MB |"
  echo "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
  for t in "${targets[@]}"; do
    log="$build/fuzz-logs/$t.log"
    stat() { sed -n "s/^stat::$1: *//p" "$log" | tail -1; }
    last=$(grep -E '^#[0-9]+[[:space:]]' "$log" | tail -1 || true)
    field() { sed -n "s/.* $1: \([0-9]*\).*/\1/p" <<<"$last"; }
    corpus=$(sed -n 's/.* corp: \([0-9]*\/[0-9]*[a-zA-Z]*\).*/\1/p' <<<"$last")
    echo "| $t | ${status_of[$t]} | $seconds | $(stat number_of_executed_units) | $(stat average_exec_per_sec) |" \
      "$(field cov) | $(field ft) | $corpus | $(stat peak_rss_mb) |"
  done
} >"$summary"
cat "$summary"

if [ ${#failed[@]} -gt 0 ]; then
  for t in "${failed[@]}"; do
    echo "fuzz: $t FAILED; its log ($build/fuzz-logs/$t.log) ends:" >&2
    tail -n 40 "$build/fuzz-logs/$t.log" >&2
  done
  echo "fuzz: the failing inputs are in $build/fuzz-artifacts/; rerun one with $build/tests/fuzz/fuzz_<target> FILE," \
    "and add it to tests/fuzz/regressions/<target>/ with its fix (docs/FUZZING.md)" >&2
  exit 1
fi
echo "fuzz: ${#targets[@]} targets, ${seconds} s each: no crash, leak, timeout or sanitizer report (${SECONDS} s in all)"
