#!/bin/sh
# Runs a command under a virtual X server (xvfb-run), again (up to four more times, waiting
# longer each time) only when the X server was not ready to accept the connection ("bad X
# server connection"), which happens on a loaded machine (three tries in a row failed so
# once in stop 42, beside benchmarks of 1024^3 volumes); any other failure is final.
#   run_xvfb.sh <command> [args...]
log=$(mktemp)
trap 'rm -f "$log"' EXIT
for attempt in 1 2 3 4 5; do
  xvfb-run -a -n $((100 + ($$ + 97 * attempt) % 800)) -s "-screen 0 1280x1024x24" "$@" > "$log" 2>&1
  status=$?
  if [ $status -eq 0 ] || ! grep -q "bad X server connection" "$log"; then
    cat "$log"
    exit $status
  fi
  echo "run_xvfb.sh: the X server was not ready (attempt $attempt); again" >&2
  sleep $((2 * attempt))
done
cat "$log"
exit $status
