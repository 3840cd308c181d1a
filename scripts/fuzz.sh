#!/usr/bin/env bash
# Builds the readers' libFuzzer targets (tests/fuzz, clang with ASan and UBSan) in build-fuzz/,
# replays the committed corpora (the sample files and the bad-input corpus) through every fuzzer
# once (-runs=0), then runs each for CAPFIT_FUZZ_SECONDS (default 60; 0 replays only),
# CAPFIT_FUZZ_JOBS at a time (default: the number of cores), seeded by those corpora. Exits
# non-zero when any input of the replay or of the fuzzing gives a crash, a leak, a sanitizer
# report, a broken reader promise (tests/fuzz/fuzz_check.h), takes more than 10 s or needs more
# than 2 GB.
#   scripts/fuzz.sh [READER...]   readers: delimited imagej wpd_csv wpd_json manifest (default all)
# Left in build-fuzz/: logs/<reader>.log, artifacts/<reader>/ (the failing inputs: crash-*,
# leak-*, timeout-*, oom-*; rerun one with build-fuzz/tests/fuzz/<reader>_fuzzer FILE) and
# corpus/<reader>/ (the inputs found, kept to seed the next run).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${CAPFIT_FUZZ_SECONDS:-60}
[[ $seconds =~ ^[0-9]+$ ]] || { echo "fuzz: CAPFIT_FUZZ_SECONDS must be a whole number of seconds, found '$seconds'" >&2; exit 2; }
jobs=${CAPFIT_FUZZ_JOBS:-$(nproc)}
readers=("$@")
[ ${#readers[@]} -gt 0 ] || readers=(delimited imagej wpd_csv wpd_json manifest)
build="$root/build-fuzz"

"$root/scripts/install-deps.sh" fuzz
mkdir -p "$build"
# RelWithDebInfo keeps NDEBUG, like the shipped build and Debian's toml++: toml++ 3.3's debug
# assertions fire on input its release build reports as a parse error (a table header '[[[a]]').
cmake -S "$root" -B "$build" -DCAPFIT_FUZZ=ON -DBUILD_TESTING=OFF -DBUILD_BENCHMARKS=OFF \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  > "$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
# Only the two reader sources and the fuzz targets are compiled (target capfit_fuzzers).
cmake --build "$build" -j "$(nproc)" --target capfit_fuzzers > "$build/build.log" 2>&1 ||
  { tail -50 "$build/build.log"; exit 1; }

# Seed directories (read recursively); tests/data/bad is the bad-input corpus.
seeds=()
for dir in tests/data/profiles tests/data/manifests tests/data/capsules data/examples tests/data/bad; do
  [ -d "$root/$dir" ] && seeds+=("$root/$dir")
done

export ASAN_OPTIONS="detect_leaks=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"
symbolizer=/usr/lib/llvm-14/bin/llvm-symbolizer
[ -x "$symbolizer" ] && export ASAN_SYMBOLIZER_PATH=${ASAN_SYMBOLIZER_PATH:-$symbolizer}

mkdir -p "$build/logs"
# The replay: every committed input through every fuzzer, deterministic and independent of the
# time given to the fuzzing.
status=0
for reader in "${readers[@]}"; do
  [ -x "$build/tests/fuzz/${reader}_fuzzer" ] || { echo "fuzz: no fuzzer '$reader'" >&2; exit 2; }
  log="$build/logs/$reader.replay.log"
  # libFuzzer may write into its first corpus directory: an empty scratch one, never the seeds.
  sink="$build/replay/$reader"
  rm -rf "$sink"
  mkdir -p "$build/artifacts/$reader" "$sink"
  if "$build/tests/fuzz/${reader}_fuzzer" -runs=0 -timeout=10 -rss_limit_mb=2048 \
       -artifact_prefix="$build/artifacts/$reader/replay-" "$sink" "${seeds[@]}" > "$log" 2>&1 &&
     ! grep -qE 'ERROR: (Address|Leak)Sanitizer|runtime error:' "$log"; then
    echo "fuzz: $reader replay ok: $(sed -n 's/.*seed corpus: files: \([0-9]*\).*/\1/p' "$log") inputs"
  else
    status=1
    echo "fuzz: $reader replay FAILED; log $log:"
    tail -60 "$log"
  fi
done
[ "$status" = 0 ] || exit "$status"
[ "$seconds" -gt 0 ] || exit 0

run() {  # reader: runs its fuzzer, leaving the exit code in logs/<reader>.rc
  local reader=$1 rc=0
  mkdir -p "$build/corpus/$reader" "$build/artifacts/$reader"
  # The first corpus directory receives the new inputs; the seeds are only read.
  "$build/tests/fuzz/${reader}_fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -dict="$root/tests/fuzz/$reader.dict" -artifact_prefix="$build/artifacts/$reader/" \
    -print_final_stats=1 "$build/corpus/$reader" "${seeds[@]}" > "$build/logs/$reader.log" 2>&1 ||
    rc=$?
  echo "$rc" > "$build/logs/$reader.rc"
}

echo "fuzz: ${readers[*]}, ${seconds} s each, $jobs at a time; seeds: ${seeds[*]#"$root/"}"
for reader in "${readers[@]}"; do
  rm -f "$build/logs/$reader.rc"
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  run "$reader" &
done
wait

for reader in "${readers[@]}"; do
  log="$build/logs/$reader.log"
  rc=$(cat "$build/logs/$reader.rc" 2>/dev/null || echo missing)
  # A report that did not stop the fuzzer still fails it.
  if [ "$rc" = 0 ] && ! grep -qE 'ERROR: (Address|Leak)Sanitizer|runtime error:' "$log"; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -1)
    echo "fuzz: $reader ok: ${runs:-?} inputs, ${cov:-cov: ?} edges, corpus $(ls "$build/corpus/$reader" | wc -l) files"
  else
    status=1
    echo "fuzz: $reader FAILED (exit code $rc); log $log; inputs in $build/artifacts/$reader/:"
    ls "$build/artifacts/$reader"
    tail -60 "$log"
  fi
done
exit $status
