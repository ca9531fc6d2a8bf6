#!/usr/bin/env bash
# Draw the pictures of docs/figures/ (docs/FIGURES.md) with deform itself: the reference jobs of
# configs/figures/ as previews (`deform preview`), Fig. 4.2's four methods side by side (oiiotool
# --mosaic of their previews, from Debian's openimageio-tools), the human's influence fields
# (`deform export weights -o W.png`) and the human's Poisson frame against its LBS frame
# (`deform diff --image`). Deterministic: the same commit draws the same bytes (oiiotool writes no
# command line or software name into the mosaics: --nosoftwareattrib).
#
#   bash scripts/figure_previews.sh        (DEFORM names the executable, default build/deform)
#
# Outputs of the jobs go where the configs say (out/, not committed); the pictures replace those in
# docs/figures/, which are committed so that the README can show them.
set -euo pipefail
cd "$(dirname "$0")/.."
deform=${DEFORM:-build/deform}
[ -x "$deform" ] || { echo "figure_previews: no executable $deform (bash scripts/build.sh, or set DEFORM)" >&2; exit 2; }
bash data-gen/debian_data.sh > /dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cache=$work/cache
mkdir -p docs/figures
size=384x384

for job in configs/figures/*.json; do
  stem=$(basename "$job" .json)
  "$deform" -q --cache "$cache" run "$job"
done
# Fig. 4.2: the square onto one concave target; harmonic spills (folds), Cauchy-Green and Szego fold
# little, the conformal map not at all. One tile per method, drawn with its triangulation over the
# checkerboard (the PLY frames are textured through the rest triangulation).
tiles=()
for m in harmonic cauchy-green szego conformal; do
  "$deform" -q --cache "$cache" preview "configs/figures/fig-4-2-$m.json" --size $size --edges -o "$work/fig-4-2-$m.png"
  tiles+=("$work/fig-4-2-$m.png")
done
oiiotool --nosoftwareattrib "${tiles[@]}" --mosaic:pad=4 4x1 -d uint8 -o docs/figures/fig-4-2-methods.png
# The same four frames coloured by their conformal distortion sigma_max / sigma_min, one range for
# all (1 to 2, saturating above; grey where a triangle folds).
tiles=()
for m in harmonic cauchy-green szego conformal; do
  "$deform" -q --cache "$cache" preview "configs/figures/fig-4-2-$m.json" --size $size --colour-by distortion --range 1,2 \
    -o "$work/fig-4-2-$m-distortion.png"
  tiles+=("$work/fig-4-2-$m-distortion.png")
done
oiiotool --nosoftwareattrib "${tiles[@]}" --mosaic:pad=4 4x1 -d uint8 -o docs/figures/fig-4-2-distortion.png
# Fig. 4.10: the Riemann map of the horse with a checkerboard, and coloured by |f'| (0 to 3, saturating
# above); Fig. 3.12: the giraffe by P2P.
"$deform" -q --cache "$cache" preview configs/figures/fig-4-10-riemann.json --size 512x512 -o docs/figures/fig-4-10-riemann.png
"$deform" -q --cache "$cache" preview configs/figures/fig-4-10-riemann.json --size $size --colour-by abs-derivative --range 0,3 \
  -o docs/figures/fig-4-10-riemann-abs-derivative.png
"$deform" -q --cache "$cache" preview configs/figures/fig-3-12-giraffe-p2p.json --frames 1 --side-by-side --size 512x512 \
  -o docs/figures/fig-3-12-giraffe-p2p.png
# Fig. 4.7 (tension) as a contact sheet of its four variants.
"$deform" -q --cache "$cache" preview configs/figures/fig-4-7-tension.json --contact-sheet docs/figures/fig-4-7-tension.png \
  --tile 256x256
# Thesis Fig. 2.1: the human's harmonic influence fields, every bone in its colour.
"$deform" -q --cache "$cache" export weights configs/human-poisson.json -o docs/figures/human-weights.png
# The human at one frame: Poisson against LBS, coloured by the distance (the error sits at the joints).
frame=200
for m in poisson lbs; do "$deform" -q --cache "$cache" run "configs/human-$m.json" --frames $frame; done
f=$(printf '%04d' $frame)
# exit 1 or 2 is diff's verdict (they differ, as they should), not a failure of the picture
"$deform" diff out/human-lbs/human.$f.obj out/human-poisson/human.$f.obj --image "$work/human-diff" > /dev/null || [ $? -le 2 ]
cp "$work/human-diff/human.$f.obj.diff.png" docs/figures/human-poisson-vs-lbs.png
echo "figure_previews: wrote $(ls docs/figures | wc -l) pictures in docs/figures/"
