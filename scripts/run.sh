#!/usr/bin/env bash
# Set-up, build, then open the workbench on the gymnastics sample session.
# Arguments replace the defaults and go to the workbench (see segue-workbench --help).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
workbench=./build/ci/workbench/app/segue-workbench
if [ $# -gt 0 ]; then
  exec "$workbench" "$@"
fi
exec "$workbench" --session sample_sessions/gymnastics/session.segue.json
