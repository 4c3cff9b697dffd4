#!/usr/bin/env bash
# The same sweep through GNU parallel with this machine as an ssh login (scripts/sshd_local.sh:
# an sshd on 127.0.0.1:22222, --sshloginfile naming it, as a cluster's hosts would be) and
# through the local engine: every job's metrics.json (but its wall-clock lines) and the merged
# files (--no-wall-clock) the same bytes (docs/sweeps.md). Exit 77 (skipped) without sshd.
#   tests/sweep/parallel_ssh_test.sh OMNISIM SOURCE_DIR
set -euo pipefail
omnisim=$1
source_dir=$2
[[ -x /usr/sbin/sshd ]] || { echo "skipped: no /usr/sbin/sshd (Debian package openssh-server)"; exit 77; }
work=$(mktemp -d /tmp/omnisim_parallel_ssh_test.XXXXXX)
cleanup() {
  "$source_dir/scripts/sshd_local.sh" stop "$work/sshd" || true
  rm -rf "$work"
}
trap cleanup EXIT
login=$("$source_dir/scripts/sshd_local.sh" start "$work/sshd")
echo "2/$login" > "$work/hosts.txt"

printf 'scenario: waypoint_odometry\nseeds: [1, 2, 3]\naxes:\n  duration: [1, 2]\n' > "$work/sweep.yaml"
"$omnisim" sweep "$work/sweep.yaml" --out "$work/ssh" --engine parallel --jobs 2 --sshloginfile "$work/hosts.txt" --no-progress
# The joblog names the ssh host for every job: they ran through it.
[[ $(grep -c "$login" "$work/ssh/parallel.joblog") == 6 ]] || { cat "$work/ssh/parallel.joblog"; exit 1; }
"$omnisim" sweep "$work/sweep.yaml" --out "$work/local" --jobs 2 --no-progress
for job in "$work"/local/jobs/*/; do
  name=$(basename "$job")
  diff <(grep -v -e '"timing\.' -e time_ms "$job/out/metrics.json") \
       <(grep -v -e '"timing\.' -e time_ms "$work/ssh/jobs/$name/out/metrics.json")
done
for dir in local ssh; do "$omnisim" merge "$work/$dir" --no-wall-clock > /dev/null; done
cmp "$work/local/sweep.csv" "$work/ssh/sweep.csv"
cmp "$work/local/summary.csv" "$work/ssh/summary.csv"
[[ $(wc -l < "$work/ssh/sweep.csv") == 7 ]]
echo "6 jobs through GNU parallel over ssh to 127.0.0.1: the same metrics and merged files as the local engine"
