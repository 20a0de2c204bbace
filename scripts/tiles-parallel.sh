#!/bin/bash
# Runs every tile of a tiled job (written by `tinopt tiles plan`) with GNU parallel, then merges them.
#   bash scripts/tiles-parallel.sh JOB OUTDIR [-j N] [--overwrite] [--resume] [-- PARALLEL-OPTIONS...]
#     -j N         tiles at once (default: nproc); each `tinopt tiles run` is one process
#     --overwrite  the merge replaces an existing OUTDIR
#     --resume     run only the tiles that failed or never ran in JOB/parallel.log (after a failure)
#     -- ...       more GNU parallel options, e.g. `-- --sshlogin 8/:,8/node2,8/node3` spreads the tiles
#                  over machines that see JOB (and tinopt) at the same path, such as an NFS folder
# The tinopt binary: $TINOPT, else build/apps/tinopt of this repository, else tinopt on PATH.
# Stops at the first failed tile (the running ones are stopped too), names it, and does not merge.
# Docs: docs/scale.md.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
me=tiles-parallel
die() { echo "$me: error: $*" >&2; exit 1; }
usage() { sed -n '2,11s/^# \{0,1\}//p' "${BASH_SOURCE[0]}" >&2; exit 2; }

jobs=$(nproc)
overwrite=() resume=() extra=() args=()
while [ $# -gt 0 ]; do
  case $1 in
    -j | --jobs) [ $# -ge 2 ] || usage; jobs=$2; shift 2 ;;
    -j*) jobs=${1#-j}; shift ;;
    --overwrite) overwrite=(--overwrite); shift ;;
    --resume) resume=(--resume-failed); shift ;;
    -h | --help) usage ;;
    --) shift; extra=("$@"); break ;;
    -*) echo "$me: unknown option $1" >&2; usage ;;
    *) args+=("$1"); shift ;;
  esac
done
[ ${#args[@]} -eq 2 ] || usage
[[ $jobs =~ ^[1-9][0-9]*$ ]] || die "-j needs a positive number of tiles at once, got '$jobs'"
job=$(realpath -m -- "${args[0]}")  # absolute: the tiles may run on other machines or in other folders
outdir=$(realpath -m -- "${args[1]}")
[ -f "$job/manifest.json" ] || die "$job/manifest.json: no tiles manifest (write one with tinopt tiles plan)"

if [ -n "${TINOPT:-}" ]; then
  tinopt=$TINOPT
  [ -x "$tinopt" ] || tinopt=$(command -v -- "$TINOPT") || die "TINOPT=$TINOPT is not an executable"
elif [ -x "$ROOT/build/apps/tinopt" ]; then
  tinopt=$ROOT/build/apps/tinopt
else
  tinopt=$(command -v tinopt) || die "no tinopt: set TINOPT, build it (bash scripts/demo.sh), or put it on PATH"
fi
tinopt=$(realpath -- "$tinopt")
command -v parallel >/dev/null || die "GNU parallel not found: apt-get install parallel"

ids=$("$tinopt" tiles list "$job") || die "'$tinopt tiles list $job' failed"
[ -n "$ids" ] || die "$job: the manifest lists no tiles"
n=$(printf '%s\n' "$ids" | wc -l)
log=$job/parallel.log
echo "$me: $n tiles of $job, $jobs at a time${resume:+ (only those not done in $log)}; log $log"

# -q: parallel quotes the command's words, so paths with spaces or quotes reach tinopt unchanged.
status=0
printf '%s\n' "$ids" |
  parallel --will-cite -q --halt now,fail=1 -j "$jobs" --joblog "$log" "${resume[@]}" "${extra[@]}" \
    "$tinopt" tiles run "$job" --tile {} || status=$?

if [ "$status" -ne 0 ]; then
  # The joblog's Seq is the line of the tile in the list; the killed ones (Signal) were stopped by --halt.
  failed=$(awk -F'\t' 'NR == FNR { id[FNR] = $0; next }
                       FNR > 1 && $7 != 0 && $8 == 0 { printf "%stile %s failed (exit %s)", sep, id[$1], $7; sep = ", " }' \
           <(printf '%s\n' "$ids") "$log")
  [ -n "$failed" ] || failed="a tile failed (parallel exited with $status)"
  echo "$me: error: $failed: see its messages above, $job/results/, and $log" >&2
  echo "$me: not merging. Re-run the tiles that did not finish, then merge, with:" >&2
  printf '  bash %q %q %q -j %s --resume%s\n' "$ROOT/scripts/tiles-parallel.sh" "$job" "$outdir" "$jobs" \
    "${overwrite:+ --overwrite}" >&2
  exit 1
fi

echo "$me: every tile done; merging into $outdir"
"$tinopt" tiles merge "$job" -o "$outdir" "${overwrite[@]}" || die "the merge failed"
