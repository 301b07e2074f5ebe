#!/usr/bin/env bash
# Reliability checks (README, "Fuzzing and sanitizers"), run by CI after the test suite (the README's
# test command), on a machine after scripts/setup.sh:
#   1. build-san/: one clang build with -DKIRCHHOFF_FUZZ=ON, so ASan + UBSan (fatal) + libFuzzer's
#      coverage on every target: the whole test suite and the three fuzz targets. -O2: at -O1
#      clang leaves Eigen's and ceres::Jet's expression templates as calls, and the Jet-heavy
#      robustness test ran > 100x its -O3 time (not done in 18 min; perf: Eigen evaluators and
#      __sanitizer_cov_trace_cmp on top);
#   2. its ctest suite under the sanitizers, but the package tests (label `package`: they build a
#      consumer project against the installed, here sanitized, library without the sanitizers) and
#      the random-problem studies (Robustness.*, and multiple shooting alone on the basin grids,
#      MultipleShooting.BasinGridStarts*: hundreds of solves with ceres::Jet residuals each; even
#      at -O2, where the instrumentation keeps Eigen's evaluators out of line, Robustness.* ran
#      > 12 min of CPU each against 3 to 7 s at -O3);
#      their stages are each run under the sanitizers by their own tests, and the studies
#      themselves on a sample (the first 8 problems of each kind, KIRCHHOFF_ROBUSTNESS_SAMPLE: every
#      stage runs on it, and every answer is re-checked by shooting);
#      the two tests that start 2 MPI ranks run last, with slow unwinding and OpenMPI's modules
#      kept loaded, so that OpenMPI's own leaks carry frames lsan.supp can name;
#   3. valgrind (memcheck) on `kirchhoff paper` from build/ (built here when missing);
#   4. each fuzz target: the seed corpus of tests/fuzz/make_seeds.py and the findings of
#      tests/fuzz/regressions/ replayed, then FUZZ_SECONDS (60) of fuzzing from FUZZ_SEED (1: every
#      run mutates in the same order, so CI's run explores what the by-hand runs of that seed did;
#      0: libFuzzer picks a seed, for runs by hand); FUZZ_SECONDS=0: the replay alone.
# Fails on any test failure, sanitizer report, valgrind error or fuzzer crash or timeout (the input
# is left in build-san/fuzz/artifacts/). Usage: scripts/check-reliability.sh (JOBS=2, FUZZ_SECONDS=60,
# FUZZ_SEED=1)
set -euo pipefail
cd "$(dirname "$0")/.."
source_dir=$PWD
jobs=${JOBS:-2}
fuzz_seconds=${FUZZ_SECONDS:-60}
fuzz_seed=${FUZZ_SEED:-1}
started=$(date +%s)
elapsed() { echo "$(( $(date +%s) - started )) s"; }

# Sanitizer reports end the process with an error; suppressions only for third-party code
# (tests/sanitizer/*.supp say why each is there).
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0"
export LSAN_OPTIONS="suppressions=$source_dir/tests/sanitizer/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$source_dir/tests/sanitizer/ubsan.supp"

echo "== 1. clang ASan + UBSan + fuzzer build (build-san/)"
cmake -S . -B build-san -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -DNDEBUG" \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DKIRCHHOFF_FUZZ=ON \
  -DKIRCHHOFF_BUILD_BENCH=OFF -DKIRCHHOFF_BUILD_DOCS=OFF ${KIRCHHOFF_SAN_CMAKE_ARGS:-} | tail -n 1
cmake --build build-san -j"$jobs"
echo "-- built ($(elapsed))"

echo "== 2. the test suite under ASan + UBSan"
mpi_tests='^(BasinProgram\.TwoMpiRanksGiveTheMapOfOne|scene_mpi)$'
studies='^(Robustness\..*|MultipleShooting\.BasinGridStartsConvergeAboveFloorsAndEveryRootPassesShooting)$'
ctest --test-dir build-san --output-on-failure -j"$jobs" -LE '^package$' -E "$mpi_tests|$studies"
echo "-- the random-problem studies (Robustness.*) on the first 8 problems of each kind ($(elapsed))"
sample_log=build-san/robustness_sample.log
if ! KIRCHHOFF_ROBUSTNESS_SAMPLE=8 build-san/tests/test_robustness > "$sample_log" 2>&1; then
  tail -n 80 "$sample_log"
  echo "test_robustness (sample): a failure or a sanitizer report under the sanitizers"
  exit 1
fi
grep -E 'all kinds|PASSED' "$sample_log"
# OpenMPI unloads its MCA components at MPI_Finalize and is built without frame pointers: its
# leaks' stacks would be one frame of an unknown module, which no suppression can name.
ASAN_OPTIONS="$ASAN_OPTIONS:fast_unwind_on_malloc=0" OMPI_MCA_mca_base_component_disable_dlclose=1 \
  ctest --test-dir build-san --output-on-failure -j"$jobs" -R "$mpi_tests"
echo "-- sanitizer suite passed ($(elapsed))"

echo "== 3. valgrind memcheck on kirchhoff paper (build/)"
if [ ! -x build/kirchhoff ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release | tail -n 1
  cmake --build build -j"$jobs" --target kirchhoff_cli
fi
valgrind_out=$(mktemp -d)
valgrind_started=$(date +%s)
# OpenMPI's own suppressions (the program initialises MPI); errors and definite leaks fail.
valgrind --tool=memcheck --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite \
  --suppressions=/usr/share/openmpi/openmpi-valgrind.supp --suppressions=tests/sanitizer/valgrind.supp \
  --log-file="$valgrind_out/memcheck.log" build/kirchhoff paper --out "$valgrind_out/paper" > "$valgrind_out/paper.txt" \
  || { tail -n 60 "$valgrind_out/memcheck.log"; echo "valgrind: errors in kirchhoff paper"; exit 1; }
grep -E "ERROR SUMMARY|definitely lost" "$valgrind_out/memcheck.log" | sed 's/^==[0-9]*== /valgrind: /'
echo "-- valgrind clean: kirchhoff paper in $(( $(date +%s) - valgrind_started )) s under memcheck"
rm -rf "$valgrind_out"

# Each target first replays its seeds and its findings (tests/fuzz/regressions/<target>) once,
# then mutates them for FUZZ_SECONDS, but the findings named *-slow: those are replayed, not
# mutated (one takes ~80 s here, and so do its mutants: they would spend the run on a few inputs).
# A fixed FUZZ_SEED makes the mutations the same from run to run up to where coverage (no timing
# in the targets, yet not bit-reproducible far out: README) makes them part; by-hand runs of the
# same seed, five to ten times longer, ran clean before this landed.
echo "== 4. libFuzzer targets: the seeds and findings replayed, then ${fuzz_seconds} s of fuzzing each (seed ${fuzz_seed})"
fuzz_dir=build-san/fuzz
rm -rf "$fuzz_dir"
python3 tests/fuzz/make_seeds.py . "$fuzz_dir/seeds"
mkdir -p "$fuzz_dir/artifacts"
summary=()
for target in reader closed_form solve; do
  mkdir -p "$fuzz_dir/corpus/$target" "$fuzz_dir/regressions/$target" "$fuzz_dir/slow/$target"
  if [ -d "tests/fuzz/regressions/$target" ]; then
    find "tests/fuzz/regressions/$target" -type f ! -name 'README*' ! -name '*-slow' -exec cp {} "$fuzz_dir/regressions/$target/" \;
    find "tests/fuzz/regressions/$target" -type f -name '*-slow' -exec cp {} "$fuzz_dir/slow/$target/" \;
  fi
  # -timeout: one input running this long (wall, on a loaded machine) is a hang (a finding):
  # 60 s, but 600 s for solve, whose short solve is up to 5 stages x 16 evaluations, each a Jet
  # Taylor integration of 1 to 2 s at -O3 under the step cap (100 s and more here); there the
  # target itself checks the work, in evaluations per stage. -rss_limit_mb: 4 GB a finding.
  timeout_seconds=60
  [ "$target" = solve ] && timeout_seconds=600
  fuzz() {  # fuzz <what> <libFuzzer arguments...>: prints the executions; a finding ends the script
    local what=$1 log="$fuzz_dir/fuzz_$target.$1.log"
    shift
    if ! "build-san/tests/fuzz/fuzz_$target" "$@" -timeout="$timeout_seconds" -rss_limit_mb=4096 -print_final_stats=1 \
         -artifact_prefix="$fuzz_dir/artifacts/$target-" > "$log" 2>&1; then
      tail -n 80 "$log" >&2
      echo "fuzz_$target ($what): crash or timeout (input in $fuzz_dir/artifacts/)" >&2
      exit 1
    fi
    sed -n 's/^stat::number_of_executed_units: *//p' "$log"
  }
  replayed=$(fuzz replay -runs=0 "$fuzz_dir/seeds/$target" "$fuzz_dir/regressions/$target" "$fuzz_dir/slow/$target")
  line="fuzz_$target: $replayed inputs replayed"
  if [ "$fuzz_seconds" -gt 0 ]; then
    executions=$(fuzz fuzzing "$fuzz_dir/corpus/$target" "$fuzz_dir/seeds/$target" "$fuzz_dir/regressions/$target" \
                 -max_total_time="$fuzz_seconds" -seed="$fuzz_seed" -reload=0)
    line+=", then $executions executions in ${fuzz_seconds} s (seed ${fuzz_seed})"
  fi
  summary+=("$line, no crash")
done
printf '%s\n' "${summary[@]}"
echo "== reliability checks passed in $(elapsed)"
