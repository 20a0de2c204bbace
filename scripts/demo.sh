#!/usr/bin/env bash
# The main job: install what is missing, build, and run the whole pipeline on the bundled road terrain.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_deps
build build -DCMAKE_BUILD_TYPE=Release
# Points -> Delaunay and optimised TINs, their contours, report.json and report.html; prints the page's path.
"$ROOT/build/apps/tinopt" run "$ROOT/testdata/road.xyz" -o "$ROOT/out/road" --overwrite
