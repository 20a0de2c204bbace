#!/usr/bin/env bash
# The main job: install what is missing, build, and triangulate the bundled road terrain.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_deps
build build -DCMAKE_BUILD_TYPE=Release
mkdir -p "$ROOT/out"
"$ROOT/build/apps/tinopt" triangulate "$ROOT/testdata/road.xyz" -o "$ROOT/out/road-delaunay.ply" --overwrite
"$ROOT/build/apps/tinopt" stats "$ROOT/out/road-delaunay.ply"
