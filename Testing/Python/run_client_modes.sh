#!/bin/sh
# pvserver (ranks as given) under xvfb-run, and a pvpython client (under xvfb-run too)
# running a client script against it; each process has a time limit and the server is
# stopped by its process id whatever happens; the client's exit status is returned.
#   run_client_modes.sh <mpirun> <pvserver> <pvpython> <ranks> <script> [script args...]
# The script is started as: pvpython <script> <script args...> with the token @PORT@
# replaced by the server's port.
set -u
mpirun="$1"; pvserver="$2"; pvpython="$3"; ranks="$4"; script="$5"; shift 5
port=$(( 12000 + $$ % 2000 ))
log=$(mktemp)
display_base=$(( 200 + $$ % 600 ))
xvfb-run -a -n $display_base -s "-screen 0 1280x1024x24" \
  timeout 280 "$mpirun" --allow-run-as-root --oversubscribe -np "$ranks" \
  "$pvserver" --server-port=$port >"$log" 2>&1 &
server=$!
ready=0
for i in $(seq 1 120); do
  if grep -q "Accepting connection" "$log"; then ready=1; break; fi
  sleep 0.5
done
if [ $ready -ne 1 ]; then
  echo "the server did not start; its log:" >&2
  cat "$log" >&2
fi
args=""
for a in "$@"; do
  [ "$a" = "@PORT@" ] && a=$port
  args="$args '$a'"
done
eval xvfb-run -a -n $((display_base + 700)) -s \"-screen 0 1280x1024x24\" \
  timeout 200 "\"$pvpython\"" "\"$script\"" $args
status=$?
# The server: xvfb-run's shell, then its children (mpirun, the ranks), by process id.
children() { for c in $(ps -o pid= --ppid "$1" 2>/dev/null); do children $c; echo $c; done; }
sleep 1
for p in $(children $server) $server; do kill $p 2>/dev/null; done
wait $server 2>/dev/null
echo "client exit status $status; server log:" >&2
head -c 3000 "$log" >&2; echo ...; tail -c 2000 "$log" >&2
rm -f "$log"
exit $status
