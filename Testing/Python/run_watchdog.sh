#!/bin/sh
# Runs a command with a watchdog: if it has not ended after <seconds>, the stacks of its
# ParaView processes (pvbatch, pvserver, pvpython) are printed with gdb, the command is
# killed, and it runs once more. A second hang, or any failure, is final.
#
# For the MPI picture tests: ParaView 5.11's pvbatch now and then (1 run in about 10 on 2
# loaded cores) starts a frame's IceT compositing on rank 0 (MPI_Comm_dup in
# icetCreateMPICommunicator) while rank 1 waits in ProcessRMIs for the render it was never
# sent, and both wait forever. The printed stacks show whether a hang is that one.
#   run_watchdog.sh <seconds> <command> [args...]
limit=$1
shift
# The processes below a process, depth first.
descendants() {
  for child in $(ps -o pid= --ppid "$1"); do
    echo "$child"
    descendants "$child"
  done
}
for attempt in 1 2; do
  "$@" &
  pid=$!
  elapsed=0
  while kill -0 "$pid" 2> /dev/null && [ "$elapsed" -lt "$limit" ]; do
    sleep 1
    elapsed=$((elapsed + 1))
  done
  if ! kill -0 "$pid" 2> /dev/null; then
    wait "$pid"
    exit $?
  fi
  echo "run_watchdog.sh: still running after ${limit} s (attempt $attempt); the stacks:" >&2
  below=$(descendants "$pid")
  for p in $below; do
    command=$(tr '\0' ' ' < /proc/"$p"/cmdline 2> /dev/null | cut -c1-200)
    case "$command" in
      *pvbatch* | *pvserver* | *pvpython*)
        echo "== process $p: $command" >&2
        if command -v gdb > /dev/null; then
          timeout 60 gdb -p "$p" -batch -ex "bt 30" 2> /dev/null | grep "^#" >&2
        fi
        ;;
    esac
  done
  kill -KILL $below "$pid" 2> /dev/null
  wait "$pid" 2> /dev/null
done
echo "run_watchdog.sh: hung twice" >&2
exit 124
