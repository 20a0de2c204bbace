# Shared by the set-up scripts: install what is missing, configure and build.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export CCACHE_BASEDIR="$ROOT"  # cache hits across clones in different folders

DEPS=(cmake g++ ninja-build ccache pkg-config
      libcgal-dev libgmp-dev libmpfr-dev libboost-dev
      libgdal-dev libgeographiclib-dev libcli11-dev nlohmann-json3-dev
      libgtest-dev libgmock-dev libbenchmark-dev libcairo2-dev
      clang libclang-rt-14-dev   # clang and its libFuzzer + sanitizer runtimes, for scripts/fuzz.sh
      time python3               # /usr/bin/time -v and the report summaries of bench/*.sh
      parallel slurm-wlm)        # the engines of tiled runs (docs/scale.md): scripts/tiles-parallel.sh runs
                                 # the tiles with GNU parallel; bench/slurm-local.sh starts a one-node Slurm
                                 # (slurm-wlm brings munge) for the test that submits a real array job

install_deps() {
  local missing=()
  for p in "${DEPS[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "Installing: ${missing[*]}"
  local sudo=()
  [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  "${sudo[@]}" apt-get update -q
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
}

# build DIR [cmake options...]; TARGET=name builds only that target (and what it needs).
build() {
  local dir=$1
  shift
  cmake -S "$ROOT" -B "$ROOT/$dir" -G Ninja "$@" >/dev/null
  cmake --build "$ROOT/$dir" -j "$(nproc)" ${TARGET:+--target "$TARGET"}
}
