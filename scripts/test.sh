#!/usr/bin/env bash
# The whole test suite from nothing: set-up, build, then every test (GUI and render tests
# under a virtual X server with Mesa, as VTK needs OpenGL). Extra arguments go to ctest,
# e.g. `./scripts/test.sh -L unit` or `-R Synth`.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
xvfb-run -a -s "-screen 0 1280x1024x24" \
  ctest --preset ci --output-on-failure --timeout 900 -j2 "$@"
