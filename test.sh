#!/usr/bin/env bash
# Installs what is missing, builds everything (warnings are errors) and runs the whole test
# suite, then the sanitizer pass: the same suite built with AddressSanitizer and
# UndefinedBehaviorSanitizer into build-sanitize/, and each libFuzzer harness briefly on its
# corpus. Exits non-zero on any failure. The slow, full-length scenario checks are not part of
# this suite; docs/testing.md says how to run them.
#   ./test.sh                 # the suite, then the sanitizer pass (what CI runs)
#   ./test.sh --sanitize      # the sanitizer pass only
#   ./test.sh --no-sanitize   # the suite only
# The normal pass runs the Python package's pytest suite (tests/python) after ctest.
set -euo pipefail
cd "$(dirname "$0")"
normal=1
sanitize=1
case "${1:-}" in
  "") ;;
  --sanitize) normal=0 ;;
  --no-sanitize) sanitize=0 ;;
  *) echo "usage: ./test.sh [--sanitize | --no-sanitize]" >&2; exit 2 ;;
esac
jobs=$(nproc 2>/dev/null || echo 2)

if ((normal)); then
  scripts/setup.sh --werror
  ctest --test-dir build --output-on-failure -j "$jobs"
  # The Python package's tests (docs/python.md), with the Python it was built for.
  if grep -q '^OMNISIM_BUILD_PYTHON:BOOL=ON' build/CMakeCache.txt; then
    python=$(sed -n 's/^Python3_EXECUTABLE:FILEPATH=//p' build/CMakeCache.txt)
    PYTHONPATH=build/python PYTHONDONTWRITEBYTECODE=1 "${python:-python3}" -m pytest -q -p no:cacheprovider tests/python
  fi
fi

if ((sanitize)); then
  echo "omnisim: sanitizer pass (ASan + UBSan, build-sanitize/)"
  scripts/setup.sh --sanitize
  source tests/sanitize/env.sh
  # The few tests that run in the normal pass only, each with its reason in the file.
  skip=$(sed -e 's/#.*//' -e 's/[[:space:]]//g' -e '/^$/d' -e 's/\./\\./g' tests/sanitize/normal_pass_only.txt | paste -sd'|')
  ctest --test-dir build-sanitize --output-on-failure -j "$jobs" ${skip:+-E "^($skip)\$"}
  echo "omnisim: each fuzzer for 20 s on its corpus"
  scripts/fuzz.sh --seconds 20 -j "$jobs"
fi
