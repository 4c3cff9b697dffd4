# Sourced by ./test.sh before the sanitizer pass (and by hand before running build-sanitize/'s
# tests or fuzzers: `source tests/sanitize/env.sh`). Every report is fatal: ASan and UBSan stop
# the process with a non-zero exit, so the test (or the omnisim it ran) fails. Leak detection
# stays on; leaks inside system libraries are suppressed only by name, in lsan.supp beside
# this file, one commented entry per library.
_omnisim_sanitize_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=0:strict_init_order=1:detect_stack_use_after_return=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=${_omnisim_sanitize_dir}/lsan.supp:print_suppressions=0"
unset _omnisim_sanitize_dir
