#!/usr/bin/env bash
# Regenerates every picture and band-study file referenced by README.md.
# Needs ../shared/data (the shared meshes) next to the repository.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -p imseg
B=target/release/imseg
D=../shared/data
F=docs/figures
mkdir -p "$F" docs/band

$B segment data/cat.obj --png "$F/cat.png" --size 360 >/dev/null
$B segment data/cat.obj -k 6 --png "$F/cat-k6.png" --size 360 >/dev/null
$B spectrum data/cat.obj --plot "$F/cat-spectrum.svg" >/dev/null
$B segment "$D/psb_dev/off/1.off" --up z --png "$F/psb-human.png" --size 360 >/dev/null
$B spectrum "$D/psb_dev/off/1.off" --plot "$F/psb-human-spectrum.svg" >/dev/null
$B segment "$D/odedstein_meshes/hand/hand_closed.obj" --png "$F/hand.png" --size 360 >/dev/null
$B spectrum "$D/odedstein_meshes/hand/hand_closed.obj" --plot "$F/hand-spectrum.svg" >/dev/null
for p in 01 04 07; do
  $B segment "$D/sumner_deformation_transfer/horse-poses/horse-$p.obj.gz" -k 7 \
    --png "$F/horse-$p.png" --size 320 >/dev/null
done
$B spectrum "$D/sumner_deformation_transfer/horse-poses/horse-01.obj.gz" --plot "$F/horse-spectrum.svg" >/dev/null

# Parts before (k-means on eigenvectors, --method kmeans) and after (the default parts stages),
# k = 2 (the benchmark's ByModel count for PSB 21, 22, 321, 322): our own cube with an attached
# box and cup with a handle (scripts/cube_box.py), two dev cups and two dev mechanical parts.
python3 scripts/cube_box.py "$F"
for m in "cube-box:$F/cube-box.obj:y" "cup-handle:$F/cup-handle.obj:z" \
         "psb21:$D/psb_dev/off/21.off:z" "psb22:$D/psb_dev/off/22.off:z" \
         "psb321:$D/psb_dev/off/321.off:z" "psb322:$D/psb_dev/off/322.off:z"; do
  IFS=: read -r n f up <<< "$m"
  for method in kmeans parts; do
    $B segment "$f" -k 2 --method "$method" --up "$up" --png "$F/$n-$method.png" --size 240 >/dev/null
  done
done
rm "$F/cube-box.obj" "$F/cup-handle.obj"

for m in "psb381:$D/psb_dev/off/381.off" "psb382:$D/psb_dev/off/382.off" \
         "horse:$D/sumner_deformation_transfer/horse-poses/horse-reference.obj.gz" \
         "armadillo:$D/odedstein_meshes/armadillo/armadillo.obj"; do
  n=${m%%:*}; f=${m#*:}
  $B band "$f" --levels 1000,2000,3000,4000 --full --csv "docs/band/$n.csv" \
    --plot "$F/band-$n.svg" --json > "docs/band/$n.json"
  $B band "$f" --levels 1000,2000,3000,4000 --full --decimator meshopt --json > "docs/band/$n-meshopt.json"
done
echo "figures written to $F and docs/band"
