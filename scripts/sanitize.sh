#!/usr/bin/env bash
# Sanitizer builds of the test suite, with clang++:
#   asan: AddressSanitizer + UndefinedBehaviorSanitizer + LeakSanitizer, the
#         whole suite (build-asan; ctest without the 'package' label, whose
#         consumer project cannot link an instrumented static library, and
#         without the 'data' label: the cross-validated evaluation on the
#         development recordings takes minutes of CPU even in Release, and
#         its code runs instrumented in the eval and gesture tests, and
#         without the 'watch' label: node and Chromium clients of the live
#         view, whose server test_foxglove_server runs instrumented)
#   tsan: ThreadSanitizer, only the tests labelled 'concurrency' (build-tsan);
#         they run the Core on 1, 2 and 4 threads
# The Python module is not built here: an instrumented extension needs the
# sanitizer runtime preloaded into the interpreter; it is tested in the
# normal build (scripts/test.sh).
# Any sanitizer report fails the script: every runtime halts on the first
# report, and the test logs are searched for reports as well.
#
# Usage: scripts/sanitize.sh [asan|tsan|all]            (default all)
# Environment: HAMMER_SANITIZE_JOBS (build and ctest jobs, default 2),
#              HAMMER_ASAN_FAULT_STEPS / HAMMER_TSAN_FAULT_STEPS (steps of the
#              long fault-injection test, default 30000 / 20000; the Release suite runs 100000).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mode="${1:-all}"
jobs="${HAMMER_SANITIZE_JOBS:-2}"

# shellcheck source=scripts/ensure_clang.sh
source "$root/scripts/ensure_clang.sh"
ensure_clang

# Ninja when it is there, unless the build directory already uses another generator.
generator_for() {  # build-dir
  if [ ! -f "$1/CMakeCache.txt" ] && command -v ninja >/dev/null 2>&1; then echo "-GNinja"; fi
}

configure() {  # build-dir sanitizers extra-args...
  local dir="$1" sanitizers="$2"
  shift 2
  # Without the ROS 2 bridge: the DDS libraries are not instrumented, and
  # the bridge's tests run in the main build.
  # shellcheck disable=SC2046
  cmake -S "$root" -B "$dir" $(generator_for "$dir") -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER="$HAMMER_CLANGXX" \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
    -DHAMMER_SANITIZE="$sanitizers" -DHAMMER_WARNINGS_AS_ERRORS=ON \
    -DHAMMER_BUILD_TESTS=ON -DHAMMER_BUILD_BENCHMARKS=OFF -DHAMMER_BUILD_FUZZERS=OFF -DHAMMER_WITH_PYTHON=OFF \
    -DHAMMER_WITH_ROS2=OFF "$@" \
    >"$dir.configure.log" 2>&1 || { cat "$dir.configure.log"; exit 1; }
}

# Fails if a log holds a sanitizer report (a belt to the halt_on_error braces).
check_logs() {  # log-file
  if grep -E -n 'ERROR: AddressSanitizer|ERROR: LeakSanitizer|WARNING: ThreadSanitizer|runtime error:' "$1"; then
    echo "sanitizer report(s) in $1" >&2
    exit 1
  fi
}

run_asan() {
  local dir="$root/build-asan"
  echo "== ASan + UBSan + LSan: build the whole suite in $dir"
  configure "$dir" "address;undefined"
  cmake --build "$dir" -j"$jobs"
  echo "== ASan + UBSan + LSan: ctest"
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
  export LSAN_OPTIONS="report_objects=1:suppressions=$root/scripts/lsan.supp"
  HAMMER_FAULT_STEPS="${HAMMER_ASAN_FAULT_STEPS:-30000}" \
    ctest --test-dir "$dir" -j"$jobs" --output-on-failure -LE "package|data|watch" \
      --output-log "$dir/ctest-asan.log"
  check_logs "$dir/ctest-asan.log"
}

run_tsan() {
  local dir="$root/build-tsan"
  echo "== TSan: build the concurrency tests in $dir"
  configure "$dir" "thread"
  # Test names are target names (hammer_add_test); build only those labelled.
  # Fixture setups they require (the decimal-comma locale: a command, not a
  # target) are left out of the list here; ctest runs them below.
  local tests
  tests=$(ctest --test-dir "$dir" -N -L concurrency -FS '.*' | sed -n 's/^ *Test *#[0-9]*: *//p')
  if [ -z "$tests" ]; then
    echo "no test labelled 'concurrency'" >&2
    exit 1
  fi
  # shellcheck disable=SC2086
  cmake --build "$dir" -j"$jobs" --target $tests
  echo "== TSan: ctest -L concurrency"
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1"
  HAMMER_FAULT_STEPS="${HAMMER_TSAN_FAULT_STEPS:-20000}" \
    ctest --test-dir "$dir" -j"$jobs" --output-on-failure -L concurrency \
      --output-log "$dir/ctest-tsan.log"
  check_logs "$dir/ctest-tsan.log"
}

case "$mode" in
  asan) run_asan ;;
  tsan) run_tsan ;;
  all) run_asan; run_tsan ;;
  *) echo "usage: $0 [asan|tsan|all]" >&2; exit 2 ;;
esac
echo "== sanitizers: no reports"
