#!/bin/bash
# Runs a command with an X display for OpenGL rendering (VTK and Qt widgets): a private Xvfb
# server, even when DISPLAY is set, because two GUI tests sharing one display (ctest -j2 under
# xvfb-run) take each other's window focus and keyboard. The server picks its own display number
# (-displayfd), so tests running in parallel never race for one; -noreset keeps it from
# resetting (and refusing connections) each time its last client disconnects.
# SEGUE_TEST_USE_DISPLAY=1 runs on the caller's DISPLAY instead, to watch a test.
if [ -n "$DISPLAY" ] && [ "${SEGUE_TEST_USE_DISPLAY:-0}" = 1 ]; then exec "$@"; fi
if ! command -v Xvfb > /dev/null; then
  if [ -n "$DISPLAY" ]; then exec "$@"; fi
  echo "run-with-display: no DISPLAY and no Xvfb (install xvfb)" >&2
  exit 1
fi
number_file=$(mktemp)
Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp -noreset 3> "$number_file" 2> /dev/null &
server=$!
for _ in $(seq 200); do
  [ -s "$number_file" ] && break
  sleep 0.05
done
if [ ! -s "$number_file" ]; then
  echo "run-with-display: Xvfb did not start" >&2
  kill "$server" 2> /dev/null
  rm -f "$number_file"
  exit 1
fi
export DISPLAY=":$(tr -d '[:space:]' < "$number_file")"
rm -f "$number_file"
"$@"
status=$?
kill "$server" 2> /dev/null
wait "$server" 2> /dev/null
exit $status
