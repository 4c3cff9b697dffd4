#!/usr/bin/env bash
# The goalkeeper of scenarios/stuttgart_keeper.yaml driven by each estimate in turn: the
# paper's four methods and the tracker. Each run is the scenario with the keeper's `use:` and
# its `defends: score_as:` set to the method, so each metrics.json holds
# stuttgart.keeper.<method>.{shots,on_target,saved,goals,save_rate}.
#
#   scripts/stuttgart_keeper.sh [OMNISIM] [OUT] [JOBS]
#
# OMNISIM: the program (build/omnisim), OUT: the folder of the runs (out/stuttgart_keeper),
# JOBS: runs at a time (2). Prints each method's save rate; the plot and the table of
# docs/results/stuttgart.md come from scripts/stuttgart_figures.py keeper.
set -euo pipefail
cd "$(dirname "$0")/.."
omnisim=${1:-build/omnisim}
out=${2:-out/stuttgart_keeper}
jobs=${3:-2}
mkdir -p "$out"
for method in omni perspective triangulation combination tracker; do
  sed -e "s/use: tracker\([,}]\)/use: ${method}\1/" -e "s/score_as: stuttgart.keeper.tracker}/score_as: stuttgart.keeper.${method}}/" \
    scenarios/stuttgart_keeper.yaml > "$out/stuttgart_keeper_${method}.yaml"
  grep -q "use: ${method}[,}]" "$out/stuttgart_keeper_${method}.yaml"
  grep -q "score_as: stuttgart.keeper.${method}}" "$out/stuttgart_keeper_${method}.yaml"
done
printf '%s\n' omni perspective triangulation combination tracker |
  xargs -P "$jobs" -I{} sh -c "'$omnisim' run '$out/stuttgart_keeper_{}.yaml' --out '$out/{}' --no-progress > '$out/{}.log' 2>&1 || { echo 'the {} run failed: $out/{}.log'; exit 1; }"
for method in omni perspective triangulation combination tracker; do
  grep -E "stuttgart\.keeper\.${method}\.(save_rate|saved|on_target|goals)" "$out/${method}.log" || true
done
