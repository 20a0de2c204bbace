#!/bin/bash
# scripts/tiles-parallel.sh with a stand-in tinopt: every tile runs once, the merge last; a failing tile
# stops the run, is named, and nothing is merged; --resume runs what did not finish. Exit 77 (skipped)
# without GNU parallel.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
command -v parallel >/dev/null || { echo "GNU parallel not found: skipped"; exit 77; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
check() {  # DESCRIPTION COMMAND...
  local what=$1
  shift
  if "$@"; then echo "ok: $what"; else echo "FAILED: $what" >&2; fails=$((fails + 1)); fi
}

# The stand-in: tiles list prints JOB/ids; tiles run records "run ID" in JOB/calls and fails for the ids
# in JOB/fail; tiles merge records "merge <tiles done> OUTDIR [--overwrite]".
stub=$tmp/stub\ bin/tinopt
mkdir -p "$(dirname "$stub")"
cat >"$stub" <<'STUB'
#!/bin/bash
set -eu
[ "$1" = tiles ] || exit 2
job=$3
case $2 in
  list) cat "$job/ids" ;;
  run)
    [ "$4" = --tile ] || exit 2
    echo "run $5" >>"$job/calls"
    sleep 0.2
    if grep -qx -- "$5" "$job/fail" 2>/dev/null; then echo "tile $5: simulated failure" >&2; exit 3; fi
    : >"$job/done-$5" ;;
  merge)
    [ "$4" = -o ] || exit 2
    echo "merge $(ls "$job" | grep -c '^done-') $5${6:+ $6}" >>"$job/calls"
    mkdir -p "$5" ;;
  *) exit 2 ;;
esac
STUB
chmod +x "$stub"
export TINOPT=$stub

job=$tmp/job\ \'a\'
out=$tmp/out\ dir
mkdir -p "$job"
echo '{"format": "tinopt-tiles", "version": 1, "tiles": []}' >"$job/manifest.json"  # read by the stub only
seq 0 5 >"$job/ids"

# 1. Every tile once, then the merge, which sees all six done.
bash "$ROOT/scripts/tiles-parallel.sh" "$job" "$out" -j 2 >"$tmp/out1" 2>&1 || { cat "$tmp/out1"; exit 1; }
check "each tile ran once" test "$(grep '^run' "$job/calls" | sort)" = "$(seq 0 5 | sed 's/^/run /')"
check "the merge ran last, after all 6 tiles" test "$(tail -1 "$job/calls")" = "merge 6 $out"
check "one merge" test "$(grep -c '^merge' "$job/calls")" = 1
check "joblog with 6 tiles" test "$(tail -n +2 "$job/parallel.log" | wc -l)" = 6

# 2. --overwrite reaches the merge.
rm -f "$job/calls" "$job"/done-*
bash "$ROOT/scripts/tiles-parallel.sh" "$job" "$out" -j 3 --overwrite >"$tmp/out2" 2>&1 || { cat "$tmp/out2"; exit 1; }
check "--overwrite reaches the merge" test "$(tail -1 "$job/calls")" = "merge 6 $out --overwrite"

# 3. A failing tile: non-zero, named, no merge.
rm -f "$job/calls" "$job"/done-*
echo 3 >"$job/fail"
status=0
bash "$ROOT/scripts/tiles-parallel.sh" "$job" "$out" -j 1 >"$tmp/out3" 2>&1 || status=$?
check "a failing tile fails the script" test "$status" -ne 0
check "the failed tile is named" grep -q "error: tile 3 failed (exit 3)" "$tmp/out3"
check "its own message is shown" grep -q "tile 3: simulated failure" "$tmp/out3"
check "no merge after a failure" bash -c '! grep -q "^merge" "$1"' _ "$job/calls"
check "no tile after the failure (-j 1, --halt now)" bash -c '! grep -q "^run [45]" "$1"' _ "$job/calls"

# 4. --resume: only the tiles that failed or never ran, then the merge.
rm -f "$job/fail" "$job/calls"
bash "$ROOT/scripts/tiles-parallel.sh" "$job" "$out" -j 2 --resume >"$tmp/out4" 2>&1 || { cat "$tmp/out4"; exit 1; }
check "--resume runs tiles 3, 4, 5 only" test "$(grep '^run' "$job/calls" | sort | tr '\n' ' ')" = "run 3 run 4 run 5 "
check "--resume merges all 6" test "$(tail -1 "$job/calls")" = "merge 6 $out"

# 5. A missing manifest, a bad TINOPT.
status=0
bash "$ROOT/scripts/tiles-parallel.sh" "$tmp/nojob" "$out" >"$tmp/out5" 2>&1 || status=$?
check "a missing manifest is an error naming it" \
  bash -c '[ "$1" -ne 0 ] && grep -q "nojob/manifest.json: no tiles manifest" "$2"' _ "$status" "$tmp/out5"
status=0
TINOPT=$tmp/none bash "$ROOT/scripts/tiles-parallel.sh" "$job" "$out" >"$tmp/out6" 2>&1 || status=$?
check "a bad TINOPT is an error" bash -c '[ "$1" -ne 0 ] && grep -q "is not an executable" "$2"' _ "$status" "$tmp/out6"

[ "$fails" -eq 0 ] || { echo "$fails check(s) failed; the script said:"; cat "$tmp"/out[1-6]; exit 1; }
