#!/usr/bin/env bash
# Segment a large mesh collection on a Slurm cluster with a job array: each task runs one
# shard of `imseg batch` into one shared output folder, and one job after the array merges
# the shards with `imseg batch-report`. `imseg batch` splits the sorted file list by name
# (`--shard i/n`), claims each model with a lock file and appends to OUT/summary.jsonl under a
# lock, so the tasks need nothing but the shared folder; a rerun of the array resumes.
#
#   scripts/slurm-batch.sh submit IN OUT [TASKS] [-- BATCH FLAGS...]   on the login node
#       submits the array (TASKS tasks, default 100) and the report job that waits for it
#   sbatch --array=0-99 scripts/slurm-batch.sh shard IN OUT [-- FLAGS]  what submit does, by hand
#   scripts/slurm-batch.sh report OUT                                    the merged report:
#       OUT/report.txt and OUT/report.json (what the dependent job runs)
#
# In a task, shard = $SLURM_ARRAY_TASK_ID of $SLURM_ARRAY_TASK_COUNT (indices 0..N-1, as
# `--array=0-N` gives), and rayon gets the task's CPUs (RAYON_NUM_THREADS =
# $SLURM_CPUS_PER_TASK). IMSEG names the binary (default: imseg on PATH). Example:
#   scripts/slurm-batch.sh submit /data/objaverse /scratch/segs 500 -- -k auto --prolongated-band
#
#SBATCH --job-name=imseg-batch
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=12:00:00
#SBATCH --output=imseg-batch-%A_%a.log
set -euo pipefail

IMSEG="${IMSEG:-imseg}"

usage() {
    sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//' >&2
    exit 2
}

# "IN OUT [-- FLAGS...]" → IN, OUT and the flags in FLAGS.
parse() {
    [ $# -ge 2 ] || usage
    IN="$1" OUT="$2"
    shift 2
    [ "${1:-}" = "--" ] && shift
    FLAGS=("$@")
}

mode="${1:-}"
[ $# -gt 0 ] && shift
case "$mode" in
    submit)
        [ $# -ge 2 ] || usage
        in="$1" out="$2"
        shift 2
        tasks=100
        if [ $# -gt 0 ] && [ "$1" != "--" ]; then tasks="$1"; shift; fi
        [ "${1:-}" = "--" ] && shift
        mkdir -p "$out"
        array=$(sbatch --parsable --array="0-$((tasks - 1))" "$0" shard "$in" "$out" -- "$@")
        sbatch --dependency="afterany:${array%%;*}" --job-name=imseg-report \
            --output="$out/report-%j.log" "$0" report "$out"
        echo "submitted array $array ($tasks shards) and its report into $out"
        ;;
    shard)
        parse "$@"
        id="${SLURM_ARRAY_TASK_ID:?run as a Slurm array task (sbatch --array=0-N)}"
        count="${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1))}"
        export RAYON_NUM_THREADS="${RAYON_NUM_THREADS:-${SLURM_CPUS_PER_TASK:-1}}"
        mkdir -p "$OUT"
        exec "$IMSEG" batch "$IN" --out "$OUT" --shard "$id/$count" ${FLAGS[@]+"${FLAGS[@]}"}
        ;;
    report)
        [ $# -eq 1 ] || usage
        "$IMSEG" batch-report "$1" > "$1/report.txt"
        "$IMSEG" batch-report "$1" --json > "$1/report.json"
        cat "$1/report.txt"
        ;;
    *)
        usage
        ;;
esac
