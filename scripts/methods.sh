#!/usr/bin/env bash
# Paired timing of the segmentation methods on one mesh: alternates fresh processes of
# `imseg segment MESH -k K --json` with `--method kmeans`, the default parts stages, and the
# parts stages on the prolongated band (`--prolongated-band`), and prints per run the wall
# seconds (GNU time), the in-process total and the parts stage's own time. Only runs adjacent
# in time compare (this host's speed drifts; BENCHMARKS.md).
#
# Usage: scripts/methods.sh MESH REPS [K]     (K default 10; needs target/release/imseg)
set -euo pipefail
if [ $# -lt 2 ]; then
    echo "usage: $0 MESH REPS [K]" >&2
    exit 2
fi
mesh=$1
reps=$2
k=${3:-10}
bin="$(dirname "$0")/../target/release/imseg"
json=$(mktemp)
trap 'rm -f "$json"' EXIT
for _ in $(seq "$reps"); do
    for variant in "--method kmeans" "--method parts" "--method parts --prolongated-band"; do
        # shellcheck disable=SC2086
        wall=$({ /usr/bin/time -f "%e" "$bin" segment "$mesh" -k "$k" $variant --json > "$json"; } 2>&1 | tail -1)
        python3 - "$json" "$variant" "$wall" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
t = {x["stage"]: x["seconds"] for x in d["timings"]}
print("%-34s wall %6.2f s  total %6.2f s  parts %5.2f s  refine %5.2f s" % (
    sys.argv[2], float(sys.argv[3]), d["total_seconds"], t.get("parts", 0.0), t.get("refine", 0.0)))
PY
    done
done
