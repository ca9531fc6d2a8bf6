#!/usr/bin/env bash
# Hardening pass, run by .ci/run after scripts/test.sh (which installs the packages, including
# clang-14 and libclang-rt-14-dev, and generates out/data):
#   1. libFuzzer targets (tests/fuzz) for the job parser and the OBJ/OFF/PLY/DMAT/TGF readers, built
#      with clang + ASan + UBSan in build-fuzz/, on a corpus made at run time from configs/, data/,
#      out/data/ and the tiny seeds in tests/fuzz/seeds/. By default each runs a fixed number of
#      inputs (about 60 s of each target on 2 cores; FUZZ_RUNS overrides them all) from the fixed seed
#      FUZZ_SEED (1): the same inputs on every run, so CI checks the code and not its luck (a 60 s
#      timed run failed CI on an input earlier runs never reached). FUZZ_SECONDS=N
#      instead explores for N s per target from a random seed: run that by hand, and turn what it finds
#      into a test in tests/mesh/test_fuzz_regressions.cpp;
#   2. the whole test suite built with ASan + UBSan at -O1 in build-sanitize/ (test executables and
#      the deform they drive only) and run by ctest.
# A crash, a sanitizer report or a non-deform exception fails the script; libFuzzer leaves the
# input in build-fuzz/findings/. Options (environment): FUZZ_RUNS, FUZZ_SEED, FUZZ_SECONDS, SKIP_FUZZ=1,
# SKIP_SANITIZE=1.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
start=$SECONDS
fuzz_seconds=${FUZZ_SECONDS:-}
# inputs per target in CI: about 60 s each at the rates measured here under load (job parser 5,000/s,
# OBJ 1,300/s, OFF 6,900/s, PLY 3,500/s, DMAT 3,400/s, TGF 4,000/s)
declare -A fuzz_runs=([job_parser]=300000 [obj_reader]=80000 [off_reader]=400000 [ply_reader]=200000
                      [dmat_reader]=200000 [tgf_reader]=240000)
budget() {  # budget TARGET: the libFuzzer options that bound a run, and their description
  if [ -n "$fuzz_seconds" ]; then
    fuzz_budget=(-max_total_time="$fuzz_seconds") budget_text="for $fuzz_seconds s"
  else
    local runs=${FUZZ_RUNS:-${fuzz_runs[$1]}}
    fuzz_budget=(-runs="$runs" -seed="${FUZZ_SEED:-1}") budget_text="for $runs runs from seed ${FUZZ_SEED:-1}"
  fi
}
jobs=${JOBS:-2}
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$root} CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}
cache=()
command -v ccache > /dev/null && cache=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# -O1 -g: about twice as fast to build as -O2 under the sanitizers, stacks still readable.
common=(-DCMAKE_BUILD_TYPE=Hardening "-DCMAKE_CXX_FLAGS_HARDENING=-O1 -g -DNDEBUG" -DCMAKE_CXX_COMPILER=clang++-14
        -DDEFORM_BUILD_BENCH=OFF "${cache[@]}")
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

if [ "${SKIP_FUZZ:-0}" != 1 ]; then
  mkdir -p build-fuzz
  log=build-fuzz/hardening-build.log
  cmake -S . -B build-fuzz "${common[@]}" -DDEFORM_SANITIZE=address,undefined -DDEFORM_BUILD_FUZZ=ON \
        -DDEFORM_BUILD_TESTS=OFF > $log 2>&1 || { cat $log; exit 1; }
  cmake --build build-fuzz -j"$jobs" --target fuzz_targets >> $log 2>&1 || { tail -50 $log; exit 1; }
  corpus=build-fuzz/corpus findings=build-fuzz/findings
  rm -rf "$corpus"
  mkdir -p "$findings"
  seed() {  # seed FORMAT FILES...: copies of the inputs into the format's corpus (at most 4 MB each;
            # libFuzzer reads the first -max_len bytes of larger ones)
    local fmt=$1
    shift
    mkdir -p "$corpus/$fmt"
    for f in "$@"; do
      [ -f "$f" ] && [ "$(stat -c %s "$f")" -le 4194304 ] && cp "$f" "$corpus/$fmt/$(echo "$f" | tr / _)"
    done
    return 0
  }
  shopt -s nullglob globstar
  seed job configs/*.json tests/fuzz/seeds/job/*
  for fmt in obj off ply dmat tgf; do
    seed "$fmt" data/**/*."$fmt" out/data/**/*."$fmt" tests/fuzz/seeds/"$fmt"/*
  done
  for t in job:job_parser obj:obj_reader off:off_reader ply:ply_reader dmat:dmat_reader tgf:tgf_reader; do
    fmt=${t%%:*} exe=build-fuzz/tests/fuzz/fuzz_${t#*:}
    budget "${t#*:}"
    echo "fuzzing ${t#*:} $budget_text ($(ls "$corpus/$fmt" | wc -l) corpus files)"
    if ! "$exe" "${fuzz_budget[@]}" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
         -artifact_prefix="$findings/${t#*:}-" -print_final_stats=1 "$corpus/$fmt" > "build-fuzz/${t#*:}.log" 2>&1; then
      tail -40 "build-fuzz/${t#*:}.log"
      echo "hardening: fuzz_${t#*:} found a failure; input in $findings/" >&2
      exit 1
    fi
    grep -E "^stat::number_of_executed_units|^stat::new_units_added" "build-fuzz/${t#*:}.log" | tr '\n' ' '
    echo
  done
fi

if [ "${SKIP_SANITIZE:-0}" != 1 ]; then
  mkdir -p build-sanitize
  log=build-sanitize/hardening-build.log
  cmake -S . -B build-sanitize "${common[@]}" -DDEFORM_SANITIZE=address,undefined > $log 2>&1 || { cat $log; exit 1; }
  targets=(deform)
  for d in tests/*/; do  # one test executable per module folder with sources (tests/fuzz is not one)
    m=$(basename "$d")
    [ "$m" != fuzz ] && compgen -G "$d*.cpp" > /dev/null && targets+=("test_$m")
  done
  cmake --build build-sanitize -j"$jobs" --target "${targets[@]}" >> $log 2>&1 || { tail -50 $log; exit 1; }
  (cd build-sanitize && ctest --output-on-failure --timeout 1500 -j"$jobs")
fi
echo "hardening passed; $((SECONDS - start)) s in all"
