#!/usr/bin/env bash
# Tiled runs against one `tinopt run` (issue 15): peak memory of one `tiles run` must follow the tile, not the
# job. Runs the road terrain of make_testdata --road (random points plus its crease and boundary points) with
# N and 4 N points at the same density, so the same tile size gives 4x the tiles; prints per-tile peak RSS,
# the merge's, and the wall times. TINOPT and MAKE_TESTDATA name the binaries (default: build/).
# Usage: bench/tiles_scale.sh [N] [TILE_SIZE] (default 250000 points, 400 m tiles). TINOPT_BENCH_JOBS=N runs
# the tiles N at a time with GNU parallel (default 1, so each tile's time is its own). TINOPT_BENCH_KERBS=K
# adds K short 2D breaklines (kerbs, 6-20 m, draped by the plan) spread over the job, N's share of them over
# N points (4 K over 4 N), given to the plan and to `run` alike; each tile's line_pieces (inserted, and read
# from constraints.bin) are then printed. TINOPT_BENCH_PONDS=P adds a --boundary: an outline 5 m inside the
# points' box with P ponds cut out of it (holes of 4-10 m, 25 m apart at least; 4 P over 4 N).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
N=${1:-250000}
TILE=${2:-400}
JOBS=${TINOPT_BENCH_JOBS:-1}
KERBS=${TINOPT_BENCH_KERBS:-0}
PONDS=${TINOPT_BENCH_PONDS:-0}
T=${TINOPT:-$ROOT/build/apps/tinopt}
MAKE_TESTDATA=${MAKE_TESTDATA:-$ROOT/build/tools/make_testdata}
WORK=${TMPDIR:-/tmp}/tinopt-tiles-scale
mkdir -p "$WORK"
peak() { awk -F: '/Maximum resident/ {gsub(/ /, "", $2); print $2 * 1024}' "$1"; }
mb() { awk -v b="$1" 'BEGIN {print b / 1e6}'; }
wall() { awk '/Elapsed \(wall clock\)/ {n = split($NF, p, ":"); s = 0; for (i = 1; i <= n; ++i) s = s * 60 + p[i]; print s}' "$1"; }
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%10s %6s %10s %12s %12s %10s %12s %10s %12s\n' points tiles tile_max tile_peak_MB tiles_sum_s merge_s merge_peak_MB run_s run_peak_MB
for n in "$N" $((4 * N)); do
  f=$WORK/road-$n.xyz
  [ -f "$f" ] || "$MAKE_TESTDATA" --road "$n" "$f" >/dev/null
  rm -rf "$WORK/job-$n" "$WORK/out-$n" "$WORK/run-$n"
  lines=()
  if [ "$KERBS" -gt 0 ] || [ "$PONDS" -gt 0 ]; then
    python3 - "$f" "$((KERBS * n / N))" "$((PONDS * n / N))" "$WORK/kerbs-$n.geojson" "$WORK/ponds-$n.geojson" <<'PY'
import json, math, random, sys
xs, ys = [], []
for line in open(sys.argv[1]):
    v = line.split()
    if len(v) >= 3 and not line.startswith("#"):
        xs.append(float(v[0])), ys.append(float(v[1]))
x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
kerbs, ponds = int(sys.argv[2]), int(sys.argv[3])
def collection(geometries):
    return {"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {}, "geometry": g} for g in geometries]}
rng = random.Random(7)
lines = []
for _ in range(kerbs):
    x, y, a, l = rng.uniform(x0 + 30, x1 - 30), rng.uniform(y0 + 30, y1 - 30), rng.uniform(0, math.pi), rng.uniform(6, 20)
    lines.append({"type": "LineString", "coordinates": [[x + t * l / 2 * math.cos(a), y + t * l / 2 * math.sin(a)] for t in (0, 1, 2)]})
json.dump(collection(lines), open(sys.argv[4], "w"))
rng = random.Random(5)
rings = [[[x0 + 5, y0 + 5], [x1 - 5, y0 + 5], [x1 - 5, y1 - 5], [x0 + 5, y1 - 5], [x0 + 5, y0 + 5]]]
taken = set()
for _ in range(100 * ponds):
    if len(rings) > ponds:
        break
    u, v = rng.uniform(x0 + 30, x1 - 30), rng.uniform(y0 + 30, y1 - 30)
    cell = (int(u // 25), int(v // 25))
    if any((cell[0] + i, cell[1] + j) in taken for i in (-1, 0, 1) for j in (-1, 0, 1)):
        continue
    taken.add(cell)
    h = rng.uniform(2, 5)
    rings.append([[u - h, v - h], [u + h, v - h], [u + h, v + h], [u, v + 1.6 * h], [u - h, v + h], [u - h, v - h]])
json.dump(collection([{"type": "Polygon", "coordinates": rings}]), open(sys.argv[5], "w"))
PY
    if [ "$KERBS" -gt 0 ]; then lines+=(--breaklines "$WORK/kerbs-$n.geojson"); fi
    if [ "$PONDS" -gt 0 ]; then lines+=(--boundary "$WORK/ponds-$n.geojson"); fi
  fi
  "$T" tiles plan "$f" -o "$WORK/job-$n" --tile-size "$TILE" --no-html -q "${lines[@]}"
  ids=$("$T" tiles list "$WORK/job-$n")
  start=$(date +%s.%N)
  echo "$ids" | parallel --will-cite -j "$JOBS" "/usr/bin/time -v '$T' tiles run '$WORK/job-$n' --tile {} -q 2> '$WORK/job-$n/time-{}.txt'"
  tiles_s=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {print b - a}')
  tile_peak=0 tile_max=0
  for id in $ids; do
    p=$(peak "$WORK/job-$n/time-$id.txt")
    [ "$p" -gt "$tile_peak" ] && tile_peak=$p
    l=$(python3 -c "import json; print(json.load(open('$WORK/job-$n/results/$id/status.json'))['points_loaded'])")
    [ "$l" -gt "$tile_max" ] && tile_max=$l
  done
  /usr/bin/time -v "$T" tiles merge "$WORK/job-$n" -o "$WORK/out-$n" -q 2> "$WORK/merge-$n.txt"
  /usr/bin/time -v "$T" run "$f" -o "$WORK/run-$n" --no-html -q "${lines[@]}" 2> "$WORK/run-$n.txt"
  printf '%10s %6s %10s %12.0f %12.1f %10.1f %12.0f %10.1f %12.0f\n' "$n" "$(echo "$ids" | wc -l)" "$tile_max" \
    "$(mb "$tile_peak")" "$tiles_s" "$(wall "$WORK/merge-$n.txt")" \
    "$(mb "$(peak "$WORK/merge-$n.txt")")" "$(wall "$WORK/run-$n.txt")" "$(mb "$(peak "$WORK/run-$n.txt")")"
  python3 - "$WORK/out-$n/report.json" "$WORK/run-$n/report.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
fa, fb = a["optimize"]["F_after"], b["optimize"]["F_after"]
print(f"           F tiles {fa:.6g}, run {fb:.6g} ({100 * (fa / fb - 1):+.2f} %); contour lines {a['contours']['optimized']['features']} vs {b['contours']['optimized']['features']}")
pieces = [s["line_pieces"]["inserted"] for s in a["tiles"]["status"] if "line_pieces" in s]
read = [s["line_pieces"]["read"] for s in a["tiles"]["status"] if "line_pieces" in s]
if pieces and a["tiles"]["status"][0]["line_pieces"]["of"]:
    print(f"           line pieces per tile: most {max(pieces)}, mean {sum(pieces) / len(pieces):.0f}, read at most {max(read)}, of {a['tiles']['status'][0]['line_pieces']['of']}")
PY
done
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
