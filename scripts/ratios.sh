#!/usr/bin/env bash
# The speed targets of issue 22, each as a ratio to a yardstick measured in this same run, the
# two sides alternated run by run, medians of REPS runs. Prints one line per target with its
# ratio and "met" or "missed", then the raw medians. Hosts differ by 3.5x; the ratios do not.
#
#   scripts/ratios.sh [REPS]        (default 5; about 25 min at 5 on a 2-core host)
#
# Environment: PEER_PYTHON (a Python with ../shared/peers/requirements.txt installed; default
# /tmp/pyb/bin/python when it exists, else python3), RATIOS_OUT (default
# ${TMPDIR:-/tmp}/imseg-ratios: the generated meshes, batch folders and a log), CARGO_TARGET_DIR.
# Run it on a quiet machine: nothing else computing.
#
# Targets (issue 22):
#   T1  whole process >= 5x the Python peer (../shared/peers/pyseg.py, CHOLMOD, single-threaded
#       BLAS), -k 10, proxy 2000, at 50k (koala), 134k (Igea), 537k (Igea, one Loop subdivision)
#   T2  QEM decimation to 2000 vertices within 2x of meshopt::simplify to the same count, same
#       process, at 50k, 134k, 933k (the armadillo, three Loop subdivisions)
#   T3  refinement at 134k and 933k in at most 60 % of the column solves (iterations x block)
#       of the binary this issue was measured with (constants below, from commit f6e3e66),
#       counted now by the report's refinement.column_solves
#   T4  imseg segment -k 10 end to end (reading included) within 2.5x of one faer Cholesky of
#       the same pencil L - sigma M (examples/solve_bench), at 933k and at 1.0M (a 1000 x 1000
#       torus); peak memory <= 3 GiB
#   T5  imseg batch of the 38 PSB dev models (-k auto and -k from-gt, default --jobs) >= 5x the
#       peer segmenting the same models with the same k in one Python process
#       (scripts/peer_batch.py, imports paid once)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
REPS="${1:-5}"
DATA="$ROOT/../shared/data"
PEER="$ROOT/../shared/peers/pyseg.py"
OUT="${RATIOS_OUT:-${TMPDIR:-/tmp}/imseg-ratios}"
TARGET="${CARGO_TARGET_DIR:-$ROOT/target}"
if [ -z "${PEER_PYTHON:-}" ]; then
    PEER_PYTHON=python3
    [ -x /tmp/pyb/bin/python ] && PEER_PYTHON=/tmp/pyb/bin/python
fi
if ! "$PEER_PYTHON" -c "import igl, scipy, sklearn" 2>/dev/null; then
    echo "error: $PEER_PYTHON cannot import the peer's packages; set PEER_PYTHON to a Python with" >&2
    echo "  pip install -r ../shared/peers/requirements.txt (and scikit-sparse for CHOLMOD)" >&2
    exit 2
fi
mkdir -p "$OUT/meshes"
LOG="$OUT/ratios.log"
: >"$LOG"
TIMES="$OUT/times"
: >"$TIMES"

# Column solves (iterations x block) of the refinement at commit f6e3e66, where this issue
# started: `imseg segment MESH -k 10 --json`, refinement.iterations x refinement.block. That
# binary already locked converged wanted pairs, so it solved fewer: 75 and 64 columns (counted
# on the same refinement code with refinement.column_solves added).
BASE_SOLVES_IGEA=98
BASE_SOLVES_ARMADILLO=84
BASE_COLUMNS_IGEA=75
BASE_COLUMNS_ARMADILLO=64

echo "building (release)..." >&2
cargo build -q --release -p imseg 2>>"$LOG"
cargo build -q --release -p imseg-halfedge --example convert 2>>"$LOG"
cargo build -q --release -p imseg-segment --example solve_bench 2>>"$LOG"
cargo bench -q -p imseg-decimate --bench decimate --no-run 2>>"$LOG"
IMSEG="$TARGET/release/imseg"
CONVERT="$TARGET/release/examples/convert"
SOLVE="$TARGET/release/examples/solve_bench"
DECIMATE_BENCH="$(ls -t "$TARGET"/release/deps/decimate-* | grep -v '\.d$' | head -1)"

KOALA="$DATA/odedstein_meshes/koala/koala.obj.gz"
IGEA="$DATA/common_3d_test_models/igea_triangles.off.gz"
IGEA4="$OUT/meshes/igea-x4.ply"
ARMA="$OUT/meshes/armadillo-x64.ply"
TORUS="$OUT/meshes/torus-1m.ply"
[ -f "$IGEA4" ] || "$CONVERT" --loop 1 "$IGEA" "$IGEA4" >>"$LOG"
[ -f "$ARMA" ] || "$CONVERT" --loop 3 "$DATA/odedstein_meshes/armadillo/armadillo.obj" "$ARMA" >>"$LOG"
[ -f "$TORUS" ] || "$CONVERT" --torus 1000 "$TORUS" >>"$LOG"

# timed KEY CMD...: runs CMD (stdout kept in $OUT/last.out) and appends "KEY wall_s peak_KiB".
timed() {
    local key=$1
    shift
    if ! /usr/bin/time -f "%e %M" -o "$OUT/time.tmp" "$@" >"$OUT/last.out" 2>"$OUT/last.err"; then
        echo "error: failed: $*" >&2
        tail -5 "$OUT/last.err" >&2
        exit 1
    fi
    echo "$key $(tail -1 "$OUT/time.tmp")" >>"$TIMES"
}
# record KEY VALUE: appends a value measured inside a process.
record() { echo "$1 $2 0" >>"$TIMES"; }
# median KEY [COLUMN]: the median of KEY's column 2 (wall s) or 3 (peak KiB).
median() {
    awk -v k="$1" -v c="${2:-2}" '$1 == k { print $c }' "$TIMES" | sort -g |
        awk '{ v[NR] = $1 } END { if (NR == 0) print "nan"; else if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}
# verdict NAME RATIO OP LIMIT DETAIL: one result line.
RESULTS="$OUT/results"
: >"$RESULTS"
verdict() {
    local ok
    ok=$(awk -v r="$2" -v l="$4" -v op="$3" 'BEGIN { print ((op == ">=" && r >= l) || (op == "<=" && r <= l)) ? "met" : "missed" }')
    printf '%-44s %8.2f  (target %s %s)  %-6s %s\n' "$1" "$2" "$3" "$4" "$ok" "$5" | tee -a "$RESULTS"
}
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.4f", a / b }'; }
PEER_RUN=(env OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 "$PEER_PYTHON")
# json_field EXPR: EXPR over `d`, the JSON the last timed command printed.
json_field() { "$PEER_PYTHON" -c "import json,sys; d=json.load(open(sys.argv[1])); print($1)" "$OUT/last.out"; }

echo "# scripts/ratios.sh, $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), REPS=$REPS, load average $(cut -d' ' -f1-3 /proc/loadavg)"

echo "T1: imseg segment against the peer..." >&2
for mesh in "$KOALA" "$IGEA" "$IGEA4"; do
    name=$(basename "$mesh")
    for _ in $(seq "$REPS"); do
        timed "t1:$name:imseg" "$IMSEG" segment "$mesh" -k 10 --json
        timed "t1:$name:kmeans" "$IMSEG" segment "$mesh" -k 10 --method kmeans --json
        timed "t1:$name:peer" "${PEER_RUN[@]}" "$PEER" "$mesh" --k 10 --proxy 2000 --proxy-above 3000 --quiet
    done
done

echo "T2: decimation against meshopt..." >&2
IMSEG_BENCH_RUNS="$REPS" IMSEG_BENCH_MESHES="$KOALA,$IGEA,$ARMA" "$DECIMATE_BENCH" --bench >"$OUT/decimate.md" 2>>"$LOG"

echo "T3, T4: refinement solves, end to end against one Cholesky..." >&2
for _ in $(seq "$REPS"); do
    timed "t3:igea:imseg" "$IMSEG" segment "$IGEA" -k 10 --json
    record "t3:igea:solves" "$(json_field "d['refinement']['column_solves']")"
    for mesh in "$ARMA" "$TORUS"; do
        name=$(basename "$mesh")
        timed "t4:$name:imseg" "$IMSEG" segment "$mesh" -k 10 --json
        [ "$mesh" = "$ARMA" ] && record "t3:arma:solves" "$(json_field "d['refinement']['column_solves']")"
        timed "t4:$name:process-chol" "$SOLVE" "$mesh" 14
        record "t4:$name:chol" "$(awk '/factor/ { print $(NF - 1) }' "$OUT/last.out")"
    done
done

echo "T5: imseg batch against the peer in one process..." >&2
for _ in $(seq "$REPS"); do
    for k in auto from-gt; do
        rm -rf "$OUT/batch-$k"
        timed "t5:$k:imseg" "$IMSEG" batch "$DATA/psb_dev" -k "$k" --out "$OUT/batch-$k"
        "${PEER_RUN[@]}" "$ROOT/scripts/peer_batch.py" "$OUT/batch-$k" >"$OUT/peer_batch.out"
        record "t5:$k:peer" "$(sed -n 's/.*seconds=//p' "$OUT/peer_batch.out")"
    done
    # --jobs 1 last: its folder is the one the stage sums below read.
    for jobs in 2 1; do
        rm -rf "$OUT/batch-jobs"
        timed "t5:jobs$jobs" "$IMSEG" batch "$DATA/psb_dev" -k auto --jobs "$jobs" --out "$OUT/batch-jobs"
    done
done

echo
for mesh in "$KOALA" "$IGEA" "$IGEA4"; do
    name=$(basename "$mesh")
    i=$(median "t1:$name:imseg")
    p=$(median "t1:$name:peer")
    km=$(median "t1:$name:kmeans")
    verdict "T1 peer / imseg, $name" "$(ratio "$p" "$i")" ">=" 5 "imseg ${i} s, peer ${p} s; --method kmeans ${km} s ($(ratio "$p" "$km")x)"
done
awk -F'|' 'NR > 3 && NF > 8 { gsub(/ /, "", $2); gsub(/[^0-9.]/, "", $9); printf "%s %s\n", $2, $9 }' "$OUT/decimate.md" | while read -r name r; do
    verdict "T2 QEM / meshopt, $name" "$r" "<=" 2 "(collapse alone, same process; table in $OUT/decimate.md)"
done
si=$(median t3:igea:solves)
sa=$(median t3:arma:solves)
verdict "T3 column solves / 7 x 14, Igea" "$(ratio "$si" "$BASE_SOLVES_IGEA")" "<=" 0.6 "$si against $BASE_SOLVES_IGEA"
verdict "T3 column solves / 6 x 14, armadillo" "$(ratio "$sa" "$BASE_SOLVES_ARMADILLO")" "<=" 0.6 "$sa against $BASE_SOLVES_ARMADILLO"
verdict "T3 column solves / f6e3e66's real, Igea" "$(ratio "$si" "$BASE_COLUMNS_IGEA")" "<=" 0.6 "$si against the $BASE_COLUMNS_IGEA it solved"
verdict "T3 column solves / f6e3e66's real, armadillo" "$(ratio "$sa" "$BASE_COLUMNS_ARMADILLO")" "<=" 0.6 "$sa against the $BASE_COLUMNS_ARMADILLO it solved"
for mesh in "$ARMA" "$TORUS"; do
    name=$(basename "$mesh")
    i=$(median "t4:$name:imseg")
    c=$(median "t4:$name:chol")
    peak=$(awk -v k=$(median "t4:$name:imseg" 3) 'BEGIN { printf "%.2f", k / 1048576 }')
    verdict "T4 imseg / one Cholesky, $name" "$(ratio "$i" "$c")" "<=" 2.5 "imseg ${i} s, Cholesky ${c} s"
    verdict "T4 peak GiB, $name" "$peak" "<=" 3 ""
done
for k in auto from-gt; do
    i=$(median "t5:$k:imseg")
    p=$(median "t5:$k:peer")
    verdict "T5 peer / imseg batch, -k $k" "$(ratio "$p" "$i")" ">=" 5 "imseg ${i} s, peer ${p} s (38 models)"
done
echo "batch -k auto: --jobs 1 $(median t5:jobs1) s, --jobs 2 $(median t5:jobs2) s, default --jobs $("$IMSEG" batch --help | awk '/--jobs/ { f = 1 } f && /\[default:/ { gsub(/.*\[default: |\].*/, ""); print; exit }') $(median t5:auto:imseg) s"
# Where a batch's time goes: each stage's seconds summed over the models of the last --jobs 1
# run (one model at a time; the band branch and the fine factorization overlap), and the
# segmentation's own total.
"$PEER_PYTHON" - "$OUT/batch-jobs" <<'PY'
import collections, glob, json, os, sys
stages, total = collections.Counter(), 0.0
for f in glob.glob(os.path.join(sys.argv[1], "*.json")):
    d = json.load(open(f))
    total += d.get("segment_seconds", 0.0)
    for t in d.get("timings", []):
        stages[t["stage"]] += t["seconds"]
print("batch -k auto --jobs 1, stage seconds summed over the models: " +
      ", ".join(f"{s} {v:.2f}" for s, v in stages.most_common(6)) + f"; segmentation {total:.2f} s")
PY
echo "load average at the end $(cut -d' ' -f1-3 /proc/loadavg); raw times in $TIMES"
