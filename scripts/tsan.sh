#!/usr/bin/env bash
# Determinism under threads, under ThreadSanitizer: a separate build (build-tsan) of the tinopt executable
# and the test executable, running only the tests that compare outputs across runs and thread counts.
# scripts/fuzz.sh runs it at the end of a fuzzing session of a minute or more per target; or run it by
# hand. Not from scripts/test.sh: a TSan build of the libraries costs about as much as the Release build.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_deps
cmake -S "$ROOT" -B "$ROOT/build-tsan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTINOPT_BUILD_BENCH=OFF \
  -DCMAKE_CXX_FLAGS="-fsanitize=thread -O1 -g" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" >/dev/null
cmake --build "$ROOT/build-tsan" -j "$(nproc)" --target tinopt tinopt_tests
# halt_on_error: a race fails the test (the CLI runs exit 66, the in-process tests abort).
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$ROOT/scripts/tsan.supp" "$ROOT/build-tsan/tests/tinopt_tests" \
  --gtest_filter='Run.SameSeedSameBytes:OptimizeAnneal.ChainsKeepTheLowestEnergyWhateverTheThreads:OptimizeAnneal.TwoRegions*:OptimizeGreedy.TilesOnTwoThreadsStillEndInALocalMinimum:Regions.Halves*:ValidateHalves.*:SampleGrid.*'
