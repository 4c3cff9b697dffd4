#!/usr/bin/env bash
# scenarios/stuttgart_decalibrated.yaml twice: as shipped (the mirror centre re-estimated from
# the rim and the front camera recalibrated online) and as the paper's robot would run it
# (neither), then the bearing-error plot and each method's error before and after the knock.
#
#   scripts/stuttgart_decalibrated.sh [OMNISIM] [OUT] [IMAGES]
#
# OMNISIM: the program (build/omnisim), OUT: the runs' folder (out/stuttgart_decalibrated),
# IMAGES: where the plots go (docs/images).
set -euo pipefail
cd "$(dirname "$0")/.."
omnisim=${1:-build/omnisim}
out=${2:-out/stuttgart_decalibrated}
images=${3:-docs/images}
mkdir -p "$out" "$images"
sed -e 's/, mirror_centre_frames: 5}/}/' -e 's/, recalibrate: true}/}/' \
  scenarios/stuttgart_decalibrated.yaml > "$out/stuttgart_decalibrated_paper.yaml"
! grep -q "mirror_centre_frames\|recalibrate: true" "$out/stuttgart_decalibrated_paper.yaml"
"$omnisim" run scenarios/stuttgart_decalibrated.yaml --out "$out/ours" --no-progress > "$out/ours.log" &
"$omnisim" run "$out/stuttgart_decalibrated_paper.yaml" --out "$out/paper" --no-progress > "$out/paper.log"
wait
/usr/bin/python3 scripts/stuttgart_figures.py decalibrated "$images" 6 \
  "as the paper's robot: no recalibration" "$out/paper" \
  "ours: mirror centre from the rim, front camera recalibrated online" "$out/ours"
