#!/usr/bin/env bash
# One tiled job the way a user runs it (issue 15): tinopt tiles plan, then scripts/tiles-parallel.sh -j JOBS
# (every tile, then the merge), then the seams checked against the merged report and against one `tinopt
# run` of the same points. Prints the wall times, each tile's peak memory, the merge's, and the checks; exits
# 1 when a check fails.
# Usage: bench/tiles_job.sh [POINTS] [TILE_SIZE] (default 20000000 road points, the plan's own tile size).
# TINOPT_BENCH_JOBS=N tiles at once (default 2); TINOPT_BENCH_RUN=0 skips the single run and its comparison.
# TINOPT and MAKE_TESTDATA name the binaries (default: build/).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
N=${1:-20000000}
TILE=${2:-}
JOBS=${TINOPT_BENCH_JOBS:-2}
RUN=${TINOPT_BENCH_RUN:-1}
T=${TINOPT:-$ROOT/build/apps/tinopt}
WORK=${TMPDIR:-/tmp}/tinopt-tiles-job
mkdir -p "$WORK"
f=$WORK/road-$N.xyz
[ -f "$f" ] || "${MAKE_TESTDATA:-$ROOT/build/tools/make_testdata}" --road "$N" "$f" >/dev/null
rm -rf "$WORK/job" "$WORK/out" "$WORK/run"
wall() { awk '/Elapsed \(wall clock\)/ {n = split($NF, p, ":"); s = 0; for (i = 1; i <= n; ++i) s = s * 60 + p[i]; print s}' "$1"; }
peak() { awk -F: '/Maximum resident/ {gsub(/ /, "", $2); print $2 * 1024}' "$1"; }
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
# GeoJSON contours, so that the checks below can read the merged lines.
/usr/bin/time -v "$T" tiles plan "$f" -o "$WORK/job" ${TILE:+--tile-size "$TILE"} --contour-format geojson --no-html -q \
  2> "$WORK/plan.txt" || { cat "$WORK/plan.txt"; exit 1; }
TINOPT=$T /usr/bin/time -v bash "$ROOT/scripts/tiles-parallel.sh" "$WORK/job" "$WORK/out" -j "$JOBS" > "$WORK/parallel.txt" \
  2> "$WORK/tiles.txt" || { cat "$WORK/parallel.txt" "$WORK/tiles.txt"; exit 1; }
echo "load after the tiles: $(cut -d' ' -f1-3 /proc/loadavg)"
if [ "$RUN" != 0 ]; then
  /usr/bin/time -v "$T" run "$f" -o "$WORK/run" --contour-format geojson --no-html -q 2> "$WORK/run.txt" ||
    { cat "$WORK/run.txt"; exit 1; }
fi
python3 - "$WORK" "$(wall "$WORK/plan.txt")" "$(peak "$WORK/plan.txt")" "$(wall "$WORK/tiles.txt")" "$JOBS" \
  "$( [ "$RUN" != 0 ] && wall "$WORK/run.txt" || echo 0)" "$( [ "$RUN" != 0 ] && peak "$WORK/run.txt" || echo 0)" <<'PY'
import glob, json, os, sys
work, plan_s, plan_peak, tiles_s, jobs, run_s, run_peak = sys.argv[1], *map(float, sys.argv[2:])
job, out = f"{work}/job", f"{work}/out"
r = json.load(open(f"{out}/report.json"))
n = r["input"]["points_read"]
tiles = []
for d in sorted(glob.glob(f"{job}/results/*/"), key=lambda p: int(os.path.basename(p.rstrip("/")))):
    s, t = json.load(open(d + "status.json")), json.load(open(d + "timings.json"))
    tiles.append((s["tile"], s["points_loaded"], t["peak_memory_bytes"], t["seconds"]["total"]))
gb = lambda b: b / 1e9
merge_s = r["timings"]["total"]
print(f"{n} points, {len(tiles)} tiles of {r['tiles']['tile_size']:g} (halo {r['tiles']['halo']:g}), {int(jobs)} at a time")
print(f"plan {plan_s:.1f} s ({gb(plan_peak):.2f} GB); tiles and merge {tiles_s:.1f} s, of which the merge {merge_s:.1f} s "
      f"({gb(r['peak_memory_bytes']):.2f} GB, {r['peak_memory_bytes'] / n:.0f} B/point); "
      f"{(plan_s + tiles_s) / n * 1e6:.1f} s per million points in all")
for tile, loaded, p, s in tiles:
    print(f"  tile {tile:3d}: {loaded:9d} points loaded, {s:7.1f} s, peak {gb(p):.2f} GB ({p / loaded:.0f} B/point loaded)")
print(f"  tiles: {sum(t[3] for t in tiles):.1f} s one after another; peak of one tile at most {gb(max(t[2] for t in tiles)):.2f} GB")
m = json.load(open(f"{job}/manifest.json"))
print(f"  the plan's estimates: {gb(m['memory_per_tile_bytes']):.2f} GB a tile, {gb(m['memory_merge_bytes']):.2f} GB the merge")
# The seams: a valid TIN of every point, each curve either a ring or ending on the outline.
bad = []
def check(ok, what):
    if not ok:
        bad.append(what)
# What Slurm is asked for (the estimates + 25 %) must cover what the steps took.
check(max(t[2] for t in tiles) <= 1.25 * m["memory_per_tile_bytes"], "a tile's peak beyond its memory estimate + 25 %")
check(r["peak_memory_bytes"] <= 1.25 * m["memory_merge_bytes"], "the merge's peak beyond its memory estimate + 25 %")
for which in ("delaunay", "optimized"):
    v = r["tins"][which]["validation"]
    check(v["ok"] and v["problem_count"] == 0, f"{which} TIN not valid: {v['problems']}")
    check(v["unused_vertices"] == 0, f"{which} TIN: {v['unused_vertices']} points not vertices")
    check(r["tins"][which]["vertices"] == n - r["input"]["duplicates_merged"], f"{which} TIN: not every point a vertex")
    c = r["contours"][which]
    loose = r["tiles"]["contour_joins"][which]["loose_ends"]
    check(loose == 2 * (c["features"] - c["closed"]), f"{which} contours: {loose} loose piece ends for {c['features'] - c['closed']} open lines")
    # The open lines end on the outline of the points: the road terrain's is its box.
    box = r["tins"][which]["bbox"]
    eps = 1e-6 * max(box["xmax"] - box["xmin"], box["ymax"] - box["ymin"])
    inside = 0
    for feature in json.load(open(f"{out}/{c['file']}"))["features"]:
        xy = feature["geometry"]["coordinates"]
        if xy[0] != xy[-1]:
            inside += sum(min(abs(x - box["xmin"]), abs(x - box["xmax"]), abs(y - box["ymin"]), abs(y - box["ymax"])) > eps
                          for x, y, *_ in (xy[0], xy[-1]))
    check(inside == 0, f"{which} contours: {inside} line ends inside the outline")
line = (f"seams checked: both TINs valid, every point a vertex, {r['contours']['optimized']['features']} optimised "
        f"contour lines ending on the outline")
if run_s:
    s = json.load(open(f"{work}/run/report.json"))
    print(f"tinopt run of the same points: {run_s:.1f} s, peak {gb(run_peak):.2f} GB ({run_peak / n:.0f} B/point)")
    for which in ("delaunay", "optimized"):
        a, b = r["tins"][which], s["tins"][which]
        check(abs(a["xy_area"] / b["xy_area"] - 1) < 1e-9, f"{which}: plan area {a['xy_area']} against run's {b['xy_area']}")
        check(a["vertices"] == b["vertices"] and a["faces"] == b["faces"], f"{which}: vertices or faces differ from run's")
    fa, fb = r["tins"]["optimized"]["energies"]["Fc"], s["tins"]["optimized"]["energies"]["Fc"]
    la, lb = r["contours"]["optimized"]["total_length"], s["contours"]["optimized"]["total_length"]
    ca, cb = r["contours"]["optimized"]["features"], s["contours"]["optimized"]["features"]
    check(abs(fa / fb - 1) < 0.01, f"F^c {fa} against run's {fb}")
    check(abs(la / lb - 1) < 0.01 and abs(ca / cb - 1) < 0.01, f"contours {ca} lines, {la} m against run's {cb}, {lb}")
    # The same triangles; each normal's rounding follows the vertex numbering, which differs (by global id here).
    ea, eb = r["tins"]["delaunay"]["energies"], s["tins"]["delaunay"]["energies"]
    check(all(abs(ea[k] / eb[k] - 1) < 1e-9 for k in ea), f"Delaunay TIN's F {ea} against run's {eb}")
    line += (f"; against run: the same plan area and Delaunay F, F^c {100 * (fa / fb - 1):+.3f} %, contours "
             f"{ca} vs {cb} lines, length {100 * (la / lb - 1):+.3f} %")
print(line + (": OK" if not bad else ": FAILED"))
for b in bad:
    print("  " + b)
sys.exit(1 if bad else 0)
PY
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
