#!/usr/bin/env bash
# tinopt run on a large road terrain: where the time goes (issue: run must spend it in triangulation and
# optimisation, not in writing or drawing). Usage: bench/run_stages.sh [POINTS] (default 1000000).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
N=${1:-1000000}
WORK=${TMPDIR:-/tmp}/tinopt-run-stages
mkdir -p "$WORK"
[ -f "$WORK/road-$N.xyz" ] || "${MAKE_TESTDATA:-$ROOT/build/tools/make_testdata}" --road "$N" "$WORK/road-$N.xyz"
/usr/bin/time -v "${TINOPT:-$ROOT/build/apps/tinopt}" run "$WORK/road-$N.xyz" -o "$WORK/out" --overwrite 2> "$WORK/time.txt" ||
  { cat "$WORK/time.txt"; exit 1; }
grep -E "Elapsed|Maximum resident" "$WORK/time.txt"
# The stage timings from report.json, with their share of the total and the peak memory after each.
python3 - "$WORK/out/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
t, peaks, n = r["timings"], r.get("peak_memory_after", {}), r["input"]["points_read"]
total = t.pop("total")
for stage, s in sorted(t.items(), key=lambda kv: -kv[1]):
    peak = f"   peak after it {peaks[stage] / n:6.1f} B/point" if stage in peaks else ""
    print(f"{stage:16s} {s:8.2f} s  {100 * s / total:5.1f} %{peak}")
print(f"{'total':16s} {total:8.2f} s")
print(f"{'peak':16s} {r['peak_memory_bytes'] / n:8.1f} B/point of {n} points")
PY
