#!/usr/bin/env bash
# The whole test suite from nothing: set-up, build, then every test (GUI and render tests
# under a virtual X server with Mesa, as VTK needs OpenGL), then every plugin parser's fuzzer
# for a few seconds from its corpus of malformed files (clang, ASan + UBSan, preset `fuzz`).
# Extra arguments go to ctest and skip the fuzzers, e.g. `./scripts/test.sh -L unit` or `-R Synth`.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
# -noreset: by default the server resets whenever its last client leaves, and a test that
# connects during that reset fails with "bad X server connection" (tests run two at a time).
xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" \
  ctest --preset ci --output-on-failure --timeout 900 -j2 "$@"
if [ $# -eq 0 ]; then
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz
  ctest --preset fuzz
fi
