#!/usr/bin/env bash
# Segment a large mesh collection on one big machine: SHARDS concurrent `imseg batch` shards
# into one output folder (GNU parallel when installed, else xargs -P), then one
# `imseg batch-report` (OUT/report.txt and OUT/report.json). The same shards as
# scripts/slurm-batch.sh runs as a job array; a rerun resumes.
#
#   scripts/parallel-batch.sh IN OUT SHARDS [-- BATCH FLAGS...]
#
# Each shard gets THREADS rayon threads (default: cores / SHARDS, at least 1), so the shards
# share the cores instead of fighting over them. IMSEG names the binary (default: imseg on
# PATH); RUNNER=xargs forces the fallback. Example, 32 cores:
#   scripts/parallel-batch.sh /data/shapenet /scratch/segs 16 -- -k auto
set -euo pipefail

IMSEG="${IMSEG:-imseg}"
if [ $# -lt 3 ]; then
    sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//' >&2
    exit 2
fi
IN="$1" OUT="$2" SHARDS="$3"
shift 3
[ "${1:-}" = "--" ] && shift
cores=$(nproc)
export RAYON_NUM_THREADS="${THREADS:-$(( cores / SHARDS > 0 ? cores / SHARDS : 1 ))}"
export IMSEG IN OUT SHARDS
mkdir -p "$OUT"

# One shard: its index is the only argument; the batch flags follow it.
shard() { "$IMSEG" batch "$IN" --out "$OUT" --shard "$1/$SHARDS" "${@:2}" > "$OUT/shard-$1.log" 2>&1; }
export -f shard

status=0
if [ "${RUNNER:-}" != xargs ] && command -v parallel > /dev/null; then
    echo "GNU parallel: $SHARDS shards, $RAYON_NUM_THREADS threads each" >&2
    seq 0 $((SHARDS - 1)) | SHELL="$(command -v bash)" parallel --will-cite -j "$SHARDS" --halt never shard {} "$@" || status=$?
else
    echo "xargs -P: $SHARDS shards, $RAYON_NUM_THREADS threads each" >&2
    seq 0 $((SHARDS - 1)) | xargs -P "$SHARDS" -I{} bash -c 'shard "$@"' _ {} "$@" || status=$?
fi
"$IMSEG" batch-report "$OUT" > "$OUT/report.txt"
"$IMSEG" batch-report "$OUT" --json > "$OUT/report.json"
cat "$OUT/report.txt"
# A shard that failed (exit 1 or 2: see its log) fails the run, after the report of the rest.
exit "$status"
