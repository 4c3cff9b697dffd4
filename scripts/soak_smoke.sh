#!/bin/sh
# A small soak (scripts/soak.py, issue 19): 20 seeded random scenarios through `omnisim run`, 3 of
# them run twice and compared. Non-zero exit if a run crashes, is refused (a generator bug),
# writes nan/inf, resets the physics or repeats differently.
#   scripts/soak_smoke.sh [OMNISIM] [SEED]     (defaults: build/omnisim, 1)
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
omnisim=${1:-$here/build/omnisim}
seed=${2:-1}
out=$(mktemp -d "${TMPDIR:-/tmp}/omnisim_soak_smoke.XXXXXX")
trap 'rm -rf "$out"' EXIT
python3 "$here/scripts/soak.py" run --seed "$seed" --count 20 --rerun 3 --out "$out" --omnisim "$omnisim"
