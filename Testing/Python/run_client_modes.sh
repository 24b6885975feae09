#!/bin/sh
# pvserver (ranks as given) under xvfb-run, and a pvpython client (under xvfb-run too)
# running a client script against it; each process has a time limit and the server is
# stopped by its process id whatever happens; the client's exit status is returned.
#   run_client_modes.sh <mpirun> <pvserver> <pvpython> <ranks> <script> [script args...]
# The script is started as: pvpython <script> <script args...> with the token @PORT@
# replaced by the server's port. On a loaded machine an X server is sometimes not ready
# for its first connection ("bad X server connection"): then the whole run is tried again,
# at most twice more; any other failure is final.
set -u
mpirun="$1"; pvserver="$2"; pvpython="$3"; ranks="$4"; script="$5"; shift 5
log=$(mktemp)
out=$(mktemp)
trap 'rm -f "$log" "$out"' EXIT
# The server: xvfb-run's shell, then its children (mpirun, the ranks), by process id.
children() { for c in $(ps -o pid= --ppid "$1" 2>/dev/null); do children $c; echo $c; done; }

attempt() {
  port=$(( 12000 + ($$ + 331 * $1) % 2000 ))
  display_base=$(( 200 + ($$ + 97 * $1) % 600 ))
  shift
  xvfb-run -a -n $display_base -s "-screen 0 1280x1024x24" \
    timeout 280 "$mpirun" --allow-run-as-root --oversubscribe -np "$ranks" \
    "$pvserver" --server-port=$port >"$log" 2>&1 &
  server=$!
  ready=0
  for i in $(seq 1 120); do
    if grep -q "Accepting connection" "$log"; then ready=1; break; fi
    if ! kill -0 $server 2>/dev/null; then break; fi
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
    timeout 200 "\"$pvpython\"" "\"$script\"" $args >"$out" 2>&1
  status=$?
  sleep 1
  for p in $(children $server) $server; do kill $p 2>/dev/null; done
  wait $server 2>/dev/null
  return $status
}

for n in 1 2 3; do
  attempt $n "$@"
  status=$?
  if [ $status -eq 0 ] || ! grep -q "bad X server connection" "$log" "$out"; then
    break
  fi
  echo "run_client_modes.sh: an X server was not ready (attempt $n); again" >&2
  sleep 2
done
cat "$out"
echo "client exit status $status; server log:" >&2
head -c 3000 "$log" >&2; echo ...; tail -c 2000 "$log" >&2
exit $status
