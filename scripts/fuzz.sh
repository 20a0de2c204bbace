#!/usr/bin/env bash
# Fuzzing: builds the libFuzzer targets of fuzz/ with clang, ASan and UBSan (build-fuzz/), runs each for
# SECONDS from its seed corpus, prints one line per target and exits non-zero on any finding.
#   bash scripts/fuzz.sh [SECONDS [TARGET...]]      SECONDS defaults to 60; all targets by default
# Seeds: testdata/, ../shared/data/las, fuzz/seeds/<target>/ and the regressions in tests/corpus/<target>/,
# copied to build-fuzz/corpus/<target>/, which keeps what the fuzzer adds from one run to the next.
# Findings (crash-*, timeout-*, oom-*, leak-*) land in build-fuzz/findings/<target>/; once fixed, each
# goes to tests/corpus/<target>/, which the test suite replays.
# FUZZ_NO_INSTALL=1: exit 77 (skipped) when clang or libFuzzer is missing instead of installing them.
# FUZZ_SEED=N: libFuzzer's random seed (the CTest smoke run uses a fixed one).
# A session of 60 seconds or more per target ends with the determinism and two-thread tests under
# ThreadSanitizer (scripts/tsan.sh, its own build-tsan/); FUZZ_TSAN=0 leaves them out.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

seconds=${1:-60}
shift || true
all=(text las laz laz_chunks ply obj off landxml levels classes crs tile_points tile_originals tile_share tile_constraints pieces manifest)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all[@]}")

libfuzzer=$(clang++ -print-file-name=libclang_rt.fuzzer-x86_64.a 2>/dev/null || true)
if [ "${FUZZ_NO_INSTALL:-0}" = 1 ]; then
  if ! command -v clang++ >/dev/null || [ ! -f "$libfuzzer" ]; then
    echo "fuzz.sh: clang++ or libFuzzer (libclang-rt-14-dev) is not installed: skipped"
    exit 77
  fi
else
  install_deps
fi

# -O1: the sanitizers' usual trade between speed and what they can still see.
echo "Building the fuzz targets in build-fuzz/ ..."
mkdir -p "$ROOT/build-fuzz"  # a fresh clone has none, and the log goes there
CC=clang CXX=clang++ TARGET=fuzz_all build build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DTINOPT_FUZZ=ON \
  -DTINOPT_BUILD_TESTS=OFF -DTINOPT_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" >"$ROOT/build-fuzz/build.log" 2>&1 ||
  { tail -n 30 "$ROOT/build-fuzz/build.log"; exit 1; }

# max_len per target: a few times the largest useful seed; longer inputs only slow the fuzzer down.
max_len() {
  case $1 in
    las | laz | laz_chunks) echo 262144 ;;
    levels | classes) echo 4096 ;;
    *) echo 16384 ;;
  esac
}

# Seeds beyond fuzz/seeds/ and tests/corpus/.
extra_seeds() {
  case $1 in
    text) ls "$ROOT"/testdata/*.xyz ;;
    las) ls "$ROOT"/../shared/data/las/*.las 2>/dev/null || true ;;
    laz) ls "$ROOT"/../shared/data/las/*.laz 2>/dev/null || true ;;
    laz_chunks)  # the sample LAZ files without their LAS header (fuzz/laz_chunks_seed.py)
      python3 "$ROOT/fuzz/laz_chunks_seed.py" "$ROOT/build-fuzz/seeds-laz_chunks" "$ROOT"/../shared/data/las/*.laz 2>/dev/null &&
        ls "$ROOT"/build-fuzz/seeds-laz_chunks/* 2>/dev/null || true ;;
  esac
}

export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0
export LSAN_OPTIONS=suppressions="$ROOT/scripts/lsan.supp":print_suppressions=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
summary=()
for t in "${targets[@]}"; do
  bin="$ROOT/build-fuzz/fuzz/fuzz_$t"
  [ -x "$bin" ] || { echo "fuzz.sh: no target '$t' (have: ${all[*]})"; exit 2; }
  corpus="$ROOT/build-fuzz/corpus/$t"
  findings="$ROOT/build-fuzz/findings/$t"
  log="$ROOT/build-fuzz/fuzz_$t.log"
  mkdir -p "$corpus" "$findings"
  for f in "$ROOT"/fuzz/seeds/"$t"/* "$ROOT"/tests/corpus/"$t"/* $(extra_seeds "$t"); do
    [ -f "$f" ] && cp -n "$f" "$corpus/"
  done
  dict=()
  [ -f "$ROOT/fuzz/dicts/${t/laz/las}.dict" ] && dict=(-dict="$ROOT/fuzz/dicts/${t/laz/las}.dict")  # LAZ is LAS
  before=$(find "$findings" -type f | wc -l)
  start=$(date +%s)
  rc=0
  "$bin" "$corpus" "${dict[@]}" -max_total_time="$seconds" -max_len="$(max_len "$t")" -rss_limit_mb=2048 \
    -timeout=10 -seed="${FUZZ_SEED:-0}" -artifact_prefix="$findings/" -print_final_stats=1 >"$log" 2>&1 || rc=$?
  elapsed=$(($(date +%s) - start))
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  new=$(($(find "$findings" -type f | wc -l) - before))
  if [ "$rc" -eq 0 ] && [ "$new" -eq 0 ]; then
    result=ok
  else
    status=1
    result="FINDING (exit $rc): $(grep -m1 -E '^==[0-9]+==ERROR|SUMMARY|runtime error|ALARM|out-of-memory' "$log" || echo 'see the log')"
    result+="; input in ${findings#"$ROOT"/}/, log ${log#"$ROOT"/}"
  fi
  line=$(printf 'fuzz_%-8s %10s runs %5s s  corpus %5s  %s' "$t" "${runs:-?}" "$elapsed" \
    "$(find "$corpus" -type f | wc -l)" "$result")
  echo "$line"
  summary+=("$line")
done
if [ "$seconds" -ge 60 ] && [ "${FUZZ_TSAN:-1}" = 1 ]; then
  start=$(date +%s)
  if bash "$ROOT/scripts/tsan.sh" >"$ROOT/build-fuzz/tsan.log" 2>&1; then
    line="tsan: ok, $(($(date +%s) - start)) s (log build-fuzz/tsan.log)"
  else
    status=1
    line="tsan: FAILED (log build-fuzz/tsan.log)"
  fi
  echo "$line"
  summary+=("$line")
fi
[ ${#summary[@]} -gt 1 ] && printf '%s\n' "---" "${summary[@]}"
exit "$status"
