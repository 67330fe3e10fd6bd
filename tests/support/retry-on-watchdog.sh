#!/bin/bash
# Runs an OpenNI2 test program, and once more if its watchdog ended it (exit 3): OpenNI2's
# Dummy driver now and then stops answering inside OpenNI2 itself, and a second process starts
# clean. Any other failure, or a second watchdog, is the test's result.
"$@"
status=$?
if [ $status -eq 3 ]; then
  echo "retry-on-watchdog: OpenNI2 stopped answering; running the test once more" >&2
  "$@"
  status=$?
fi
exit $status
