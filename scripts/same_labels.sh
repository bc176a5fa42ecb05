#!/usr/bin/env bash
# Are two imseg binaries' labels byte-identical? Runs `imseg segment` (default options, -k auto)
# on the cat and on every Sumner pose, and `imseg batch` of the PSB dev models with -k auto and
# -k from-gt, with both binaries, then compares every .seg file.
#
#   scripts/same_labels.sh OLD_BINARY NEW_BINARY [DATA_DIR]
#
# Prints one line per difference and a total; exits 1 if any file differs.
set -euo pipefail
old=$1
new=$2
data=${3:-"$(dirname "$0")/../../shared/data"}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

meshes=("$data/odedstein_meshes/cat/cat-low-resolution.obj")
for f in "$data"/sumner_deformation_transfer/*-poses/*.obj.gz; do
    meshes+=("$f")
done

run() { # run BINARY TAG
    local bin=$1 tag=$2
    mkdir -p "$work/$tag/segment"
    for m in "${meshes[@]}"; do
        local name
        name=$(basename "$m")
        "$bin" segment "$m" --seg "$work/$tag/segment/${name%%.*}.seg" >/dev/null 2>&1 ||
            echo "$tag: segment failed on $m" >&2
    done
    for k in auto from-gt; do
        "$bin" batch "$data/psb_dev" -k "$k" --out "$work/$tag/batch-$k" >/dev/null 2>&1 ||
            echo "$tag: batch -k $k failed" >&2
    done
}
run "$old" old
run "$new" new

same=0
differ=0
while IFS= read -r -d '' f; do
    rel=${f#"$work/old/"}
    if cmp -s "$f" "$work/new/$rel"; then
        same=$((same + 1))
    else
        echo "differs: $rel"
        differ=$((differ + 1))
    fi
done < <(find "$work/old" -name '*.seg' -print0 | sort -z)
echo "$same .seg files identical, $differ differ"
[ "$differ" -eq 0 ]
