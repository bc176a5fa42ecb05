#!/usr/bin/env bash
# Paired PSB batch time per model of the two methods: alternates `imseg batch DIR -k from-gt
# --jobs 2` with `--method kmeans` and with the default parts stages into fresh folders and
# prints each run's wall seconds per model and its mean 1 − RI.
#
# Usage: scripts/parts_batch_cost.sh [DIR] [REPS]   (DIR default ../shared/data/psb_dev, REPS 2)
set -euo pipefail
dir=${1:-../shared/data/psb_dev}
reps=${2:-2}
bin="$(dirname "$0")/../target/release/imseg"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for r in $(seq "$reps"); do
    for method in kmeans parts; do
        rm -rf "$out/$method"
        start=$(date +%s.%N)
        "$bin" batch "$dir" --out "$out/$method" -k from-gt --jobs 2 --method "$method" >/dev/null 2>&1
        end=$(date +%s.%N)
        n=$(wc -l < "$out/$method/summary.jsonl")
        ri=$("$bin" batch-report "$out/$method" | awk '/^overall/ {print $5}')
        python3 -c "print('run $r %-7s %d models, %.3f s per model, 1-RI %s' % ('$method', $n, ($end - $start) / $n, '$ri'))"
    done
done
