#!/usr/bin/env bash
# Paired before/after timing: alternates fresh processes of two or more imseg binaries on one
# mesh, `imseg segment MESH -k 10 --json`, and prints per run the wall and user seconds and
# peak RSS (GNU time), the in-process total and the decimate / factorize / refine stage times
# and the refinement's iteration count. This host's speed drifts from minute to minute, so
# only runs adjacent in time compare (BENCHMARKS.md).
#
# Usage: scripts/paired.sh MESH REPS BIN [BIN...]
# Needs GNU time (/usr/bin/time) and python3 (standard library only).
set -euo pipefail
if [ $# -lt 3 ]; then
    echo "usage: $0 MESH REPS BIN [BIN...]" >&2
    exit 2
fi
mesh=$1
reps=$2
shift 2
json=$(mktemp)
trap 'rm -f "$json"' EXIT
for _ in $(seq "$reps"); do
    for bin in "$@"; do
        t=$({ /usr/bin/time -f "%e %U %M" "$bin" segment "$mesh" -k 10 --json > "$json"; } 2>&1 | tail -1)
        s=$(python3 - "$json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
t = {x["stage"]: x["seconds"] for x in d["timings"]}
r = d.get("refinement") or {}
print("total %.2f decimate %.2f factorize %.2f refine %.2f iterations %s" % (
    d["total_seconds"], t.get("decimate", 0), t.get("factorize", 0), t.get("refine", 0),
    r.get("iterations", "-")))
PY
)
        read -r wall user kb <<< "$t"
        echo "$(basename "$bin"): wall ${wall} s, user ${user} s, peak ${kb} KB; ${s}"
    done
done
