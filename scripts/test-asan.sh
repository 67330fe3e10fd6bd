#!/usr/bin/env bash
# The command-line tests under AddressSanitizer + UndefinedBehaviorSanitizer (preset `asan`:
# Debug, -fno-sanitize-recover, so any report fails its test). Outside CI: the second full build
# it needs would take CI past its time budget (docs/testing.md gives the times).
# Extra arguments go to ctest, e.g. `./scripts/test-asan.sh -R Graph`.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake --preset asan >/dev/null
# The CLI test programs, the `segue` program they run, and the plugins it loads.
targets=$(sed -n 's/^segue_add_test(\(test_cli_[a-z_]*\).*/\1/p' tests/cli/CMakeLists.txt)
# shellcheck disable=SC2086
cmake --build build/asan -j2 --target $targets segue_all_plugins segue_virtual_camera
# Leaks are reported too; a test fails on the first report of any kind.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS="suppressions=$PWD/tests/support/lsan-suppressions.txt"
ctest --test-dir build/asan/tests/cli --output-on-failure --timeout 1800 -j2 "$@"
