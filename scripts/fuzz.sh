#!/usr/bin/env bash
# Runs the libFuzzer harnesses of fuzz/ (built into build-sanitize/fuzz/ by
# scripts/setup.sh --sanitize, which this script calls), each for a given time, one after the
# other, and prints one line per harness: executions, coverage (cov: edges, ft: features),
# corpus size, and FAIL with the artifact when it found a crash, a hang (an input slower than
# 10 s), a leak, a sanitizer report or an allocation past 2 GiB.
#   scripts/fuzz.sh [--minutes N | --seconds N] [-j JOBS] [HARNESS...]
# Default: every harness, 10 minutes each, one at a time. -j runs that many harnesses at once.
# Each harness starts from its seeds (the shipped files, read only: cameras/, worlds/, ...,
# and fuzz/corpus/NAME/ when present) and grows build-sanitize/fuzz/corpus/NAME/, kept between
# runs. Crashing inputs are written to build-sanitize/fuzz/artifacts/; logs to
# build-sanitize/fuzz/logs/NAME.log. Exit 1 when any harness failed.
set -euo pipefail
cd "$(dirname "$0")/.."

ALL=(camera_file_fuzzer world_file_fuzzer scene_file_fuzzer scenario_file_fuzzer
     colours_fuzzer beacon_map_fuzzer project_stdin_fuzzer unproject_stdin_fuzzer)
seeds_of() {
  case "$1" in
    camera_file_fuzzer) echo cameras ;;
    world_file_fuzzer | beacon_map_fuzzer) echo worlds ;;
    scene_file_fuzzer) echo scenes ;;
    scenario_file_fuzzer) echo scenarios ;;
    colours_fuzzer) echo colours ;;
    project_stdin_fuzzer) echo fuzz/corpus/project ;;
    unproject_stdin_fuzzer) echo fuzz/corpus/unproject ;;
    *) echo "scripts/fuzz.sh: unknown harness '$1' (one of: ${ALL[*]})" >&2; exit 2 ;;
  esac
}

seconds=600
jobs=1
harnesses=()
while (($#)); do
  case "$1" in
    --minutes) seconds=$(($2 * 60)); shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    -j) jobs=$2; shift 2 ;;
    -h | --help) sed -n '2,13p' "$0"; exit 0 ;;
    *) seeds_of "$1" >/dev/null; harnesses+=("$1"); shift ;;
  esac
done
((${#harnesses[@]})) || harnesses=("${ALL[@]}")

scripts/setup.sh --sanitize "${harnesses[@]}" >/dev/null
source tests/sanitize/env.sh
out=build-sanitize/fuzz
mkdir -p "$out/logs" "$out/artifacts"

run_one() {
  local name=$1 seeds extra=()
  seeds=$(seeds_of "$name")
  mkdir -p "$out/corpus/$name"
  [[ -d "fuzz/corpus/$name" ]] && extra+=("fuzz/corpus/$name")
  local dict=()
  [[ "$name" == *_stdin_fuzzer ]] || dict=(-dict=fuzz/yaml.dict)
  # The shipped folders hold a README.md beside the YAML files; it is a seed like any other.
  if "$out/$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -malloc_limit_mb=2048 -max_len=65536 -print_final_stats=1 "${dict[@]}" \
      -artifact_prefix="$out/artifacts/$name-" \
      "$out/corpus/$name" "$seeds" "${extra[@]}" >"$out/logs/$name.log" 2>&1; then
    status=ok
  else
    status="FAIL (see $out/logs/$name.log; artifacts: $out/artifacts/$name-*)"
  fi
  local runs stats
  runs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$out/logs/$name.log" |
         grep -oE '[0-9]+$' || echo "?")
  stats=$(grep -E '^#[0-9]+' "$out/logs/$name.log" | tail -1 |
          grep -oE 'cov: [0-9]+ ft: [0-9]+ corp: [0-9]+/[0-9a-zA-Z]+' || echo "no stats")
  printf '%-24s %ss  %s runs  %s  %s\n' "$name" "$seconds" "$runs" "$stats" "$status"
  [[ $status == ok ]]
}

failed=0
pids=()
for name in "${harnesses[@]}"; do
  run_one "$name" &
  pids+=($!)
  if ((${#pids[@]} >= jobs)); then
    wait "${pids[0]}" || failed=1
    pids=("${pids[@]:1}")
  fi
done
for pid in "${pids[@]}"; do wait "$pid" || failed=1; done
exit "$failed"
