#!/usr/bin/env bash
# The main job: install what is missing, build, triangulate and optimise the bundled road terrain.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_deps
build build -DCMAKE_BUILD_TYPE=Release
mkdir -p "$ROOT/out"
tinopt="$ROOT/build/apps/tinopt"
"$tinopt" triangulate "$ROOT/testdata/road.xyz" -o "$ROOT/out/road-delaunay.ply" --overwrite
"$tinopt" optimize "$ROOT/out/road-delaunay.ply" -o "$ROOT/out/road-optimized.ply" \
  --report "$ROOT/out/road-optimized.json" --overwrite
for tin in road-delaunay road-optimized; do
  echo
  "$tinopt" stats "$ROOT/out/$tin.ply"
done
