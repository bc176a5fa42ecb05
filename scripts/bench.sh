#!/usr/bin/env bash
# Every imseg benchmark in release, one command: the crate benches (assembly, eigen, decimate,
# render), the pipeline bench one case per process under /usr/bin/time -v (peak RSS), the
# command line end to end on the subdivided meshes, and the Python-peer comparison.
#
#   scripts/bench.sh [all|crates|pipeline|cli|peer]...     (default: all)
#
# Environment: CARGO_TARGET_DIR (default target/), BENCH_OUT (default
# ${TMPDIR:-/tmp}/imseg-bench: logs and the subdivided meshes written as PLY, about 120 MB),
# PEER_PYTHON (default /work/pyenv/bin/python; the peer part stops with exit code 2 and the
# set-up commands when it cannot import the peer's packages), PEER_SPHERE (the peer's 655k-vertex icosphere
# OFF from ../shared/peers/make_meshes.py; compared when the file exists).
# Results are printed as Markdown; BENCHMARKS.md holds one full run.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
TARGET="${CARGO_TARGET_DIR:-$ROOT/target}"
OUT="${BENCH_OUT:-${TMPDIR:-/tmp}/imseg-bench}"
DATA="$ROOT/../shared/data"
PEER_PYTHON="${PEER_PYTHON:-/work/pyenv/bin/python}"
PEER_SPHERE="${PEER_SPHERE:-${TMPDIR:-/tmp}/peer-meshes/sphere_s8.off}"
mkdir -p "$OUT"
parts=("$@")
[ ${#parts[@]} -eq 0 ] && parts=(all)
want() { for p in "${parts[@]}"; do [ "$p" = all ] || [ "$p" = "$1" ] && return 0; done; return 1; }

echo "# imseg benchmarks, $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"

if want crates; then
    for b in "imseg-laplacian assembly" "imseg-lanczos eigen" "imseg-decimate decimate" "imseg-render render"; do
        set -- $b
        echo; echo "## cargo bench -p $1 --bench $2 (load average $(cut -d' ' -f1-3 /proc/loadavg))"
        cargo bench -j 2 -p "$1" --bench "$2" 2>"$OUT/$2.stderr" | tee "$OUT/$2.log" || echo "($1 $2 failed, see $OUT/$2.stderr)"
    done
fi

if want pipeline || want cli; then
    cargo bench -j 2 -p imseg-segment --bench pipeline --no-run 2>"$OUT/build-pipeline.stderr" \
        || { cat "$OUT/build-pipeline.stderr"; exit 1; }
    # The bench binary cargo just built (newest pipeline-* executable).
    BIN="$(ls -t "$TARGET"/release/deps/pipeline-* | grep -v '\.d$' | head -1)"
fi

if want pipeline; then
    echo; echo "## Pipeline, k = 10: multiresolution vs direct full-resolution solve (one process per case)"
    for c in psb1 koala igea igea-x4 armadillo-x64 spmv; do
        echo; echo "### $c (load average $(cut -d' ' -f1-3 /proc/loadavg))"
        /usr/bin/time -v "$BIN" "$c" --write "$OUT/meshes" 2>"$OUT/$c.time" | tee "$OUT/$c.log"
        rss=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$OUT/$c.time")
        wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {print $2}' "$OUT/$c.time")
        echo "process: wall $wall, peak RSS $((rss / 1024)) MiB (/usr/bin/time -v)"
    done
    echo; echo "## Summary (multires_peak_mib: VmHWM after the multiresolution runs, before any direct solve)"
    grep -h '^RESULT' "$OUT"/{psb1,koala,igea,igea-x4,armadillo-x64,spmv}.log 2>/dev/null || true
fi

if want cli; then
    cargo build -j 2 --release -p imseg 2>"$OUT/build-imseg.stderr" || { cat "$OUT/build-imseg.stderr"; exit 1; }
    echo; echo "## imseg segment MESH -k 10 --json, end to end (binary PLY written by the pipeline bench)"
    echo "| mesh | #V | run | process wall s | process cpu s | pipeline s (total_seconds) | peak RSS MiB | load avg |"
    echo "|---|---:|---:|---:|---:|---:|---:|---|"
    for c in igea-x4 armadillo-x64; do
        f="$OUT/meshes/$c.ply"
        if [ ! -f "$f" ]; then echo "skipping $c: $f absent (run the pipeline part first)"; continue; fi
        # Three runs when one takes under 10 s, else one.
        r=0; runs=3
        while [ $r -lt $runs ]; do
            r=$((r + 1))
            /usr/bin/time -v "$TARGET/release/imseg" segment "$f" -k 10 --json >"$OUT/cli-$c.json" 2>"$OUT/cli-$c.time"
            rss=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$OUT/cli-$c.time")
            wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {print $2}' "$OUT/cli-$c.time")
            cpu=$(awk -F': ' '/(User|System) time \(seconds\)/ {s += $2} END {print s}' "$OUT/cli-$c.time")
            python3 - "$OUT/cli-$c.json" "$c" "$r" "$wall" "$rss" "$(cut -d' ' -f1-3 /proc/loadavg)" "$cpu" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
m, s = sys.argv[4].split(":")[-2:]
wall = float(m) * 60 + float(s)
print("| %s | %d | %s | %.2f | %.2f | %.3f | %d | %s |" % (sys.argv[2], r["vertices"], sys.argv[3], wall,
      float(sys.argv[7]), r["total_seconds"], int(sys.argv[5]) // 1024, sys.argv[6]))
print("|   stages: " + ", ".join("%s %.3f" % (t["stage"], t["seconds"]) for t in r["timings"]) + " |")
EOF
            secs=$(awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, a, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + a[i]; print int(s)}' "$OUT/cli-$c.time")
            [ $r -eq 1 ] && [ "$secs" -ge 10 ] && runs=1
        done
    done
fi

if want peer; then
    if ! "$PEER_PYTHON" -c 'import numpy, scipy, trimesh, igl' 2>/dev/null; then
        echo "scripts/bench.sh peer: $PEER_PYTHON cannot import the peer's packages (numpy, scipy, trimesh, igl)." >&2
        echo "Set PEER_PYTHON, or build the environment once:" >&2
        echo "  apt-get install libsuitesparse-dev   # for scikit-sparse (CHOLMOD)" >&2
        echo "  python3 -m venv /work/pyenv && /work/pyenv/bin/pip install -r ../shared/peers/requirements.txt" >&2
        exit 2
    fi
    cargo build -j 2 --release -p imseg 2>"$OUT/build-imseg.stderr" || { cat "$OUT/build-imseg.stderr"; exit 1; }
    echo; echo "## Python peer (pyseg.py --k 10 --proxy 2000; its solver, CHOLMOD when scikit-sparse is installed, is in the table) vs imseg segment -k 10"
    meshes=("$DATA/psb_dev/off/1.off" "$DATA/odedstein_meshes/koala/koala.obj.gz"
            "$DATA/common_3d_test_models/igea_triangles.off.gz")
    [ -f "$PEER_SPHERE" ] && meshes+=("$PEER_SPHERE")
    python3 scripts/peer_compare.py --imseg "$TARGET/release/imseg" --python "$PEER_PYTHON" "${meshes[@]}" \
        | tee "$OUT/peer.log"
fi
