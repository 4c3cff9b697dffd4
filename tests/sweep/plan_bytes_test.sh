#!/usr/bin/env bash
# The plan's bytes (docs/sweeps.md, "The sweep's folder"): tests/sweep/data/plan/sweep.yaml (two
# worlds, props, a camera file's key, a sensor key the base lacks; 16 jobs) planned now gives
# jobs.csv, sweep.yaml and every job's files with the SHA-256 sums in expected.sha256, which the
# plan before the world cache (commit 4ec76fc: every job's world read from its file) wrote.
# jobs.txt and slurm.sh are left out: they name the folder's absolute path.
#   tests/sweep/plan_bytes_test.sh OMNISIM SOURCE_DIR
set -euo pipefail
omnisim=$1
data=$2/tests/sweep/data/plan
work=$(mktemp -d /tmp/omnisim_plan_bytes.XXXXXX)
trap 'rm -rf "$work"' EXIT
"$omnisim" sweep "$data/sweep.yaml" --out "$work/plan" --engine slurm --no-progress > /dev/null
cd "$work/plan"
sha256sum --check --quiet "$data/expected.sha256"
# Nothing beyond the listed files (the two engines' own files aside).
diff <(find jobs -type f | sort) <(awk '$2 ~ /^jobs\// {print $2}' "$data/expected.sha256" | sort)
echo "plan bytes: $(wc -l < "$data/expected.sha256") files as expected"
