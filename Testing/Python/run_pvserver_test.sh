#!/bin/sh
# A 2-rank pvserver and a pvpython client running test_mpi.py in client mode; every
# process has a time limit, and the server is stopped whatever happens.
#   run_pvserver_test.sh <mpirun> <pvserver> <pvpython> <plugin> <reference.npz> <test_mpi.py>
set -u
mpirun="$1"; pvserver="$2"; pvpython="$3"; plugin="$4"; reference="$5"; script="$6"
port=$(( 11000 + $$ % 1000 ))
log=$(mktemp)
timeout 240 "$mpirun" --allow-run-as-root --oversubscribe -np 2 "$pvserver" --server-port=$port >"$log" 2>&1 &
server=$!
for i in $(seq 1 60); do
  grep -q "Accepting connection" "$log" && break
  sleep 0.5
done
timeout 180 "$pvpython" "$script" "$plugin" client "$reference" "$port"
status=$?
kill $server 2>/dev/null
pkill -f -- "--server-port=$port" 2>/dev/null
wait $server 2>/dev/null
if [ $status -ne 0 ]; then
  echo "client failed ($status); server log:" >&2
  tail -20 "$log" >&2
fi
rm -f "$log"
exit $status
