#!/usr/bin/env bash
# The whole test suite: install what is missing, build, run ctest; then again under ASan + UBSan.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_deps
build build -DCMAKE_BUILD_TYPE=Release
ctest --test-dir "$ROOT/build" --output-on-failure -j "$(nproc)"
# Sanitizers: no benchmarks, -O1 keeps the suite quick while still catching what -O0 would.
build build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTINOPT_SANITIZE=ON -DTINOPT_BUILD_BENCH=OFF \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 LSAN_OPTIONS=suppressions="$ROOT/scripts/lsan.supp":print_suppressions=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$ROOT/build-asan" --output-on-failure -j "$(nproc)"
