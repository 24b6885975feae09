#!/bin/sh
# The link to the Color Map Editor across a state file, in the real ParaView GUI under a
# virtual X server, played by ParaView's test player with the plugin found through
# PV_PLUGIN_PATH: one ParaView opens a volume, makes a Metropolis Point Sampler (Apply)
# and saves the state (state_save.xml); a second, fresh ParaView loads it (File > Load
# State), an opacity edit enables Apply, and Apply re-samples once with the edited curve
# (state_load.xml). state_check.py checks each step. Pass if RESULT_STATE ends with
# 'passed'.
#   run_gui_state.sh <plugin.so> <output folder>
set -u
here=$(cd "$(dirname "$0")" && pwd)
export METROPOLIS_GUI_OUTPUT="$2"
rm -rf "$METROPOLIS_GUI_OUTPUT"
mkdir -p "$METROPOLIS_GUI_OUTPUT"
export PV_PLUGIN_PATH
PV_PLUGIN_PATH=$(dirname "$1")
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
status=0
for session in save load; do
  xvfb-run -a -n $((100 + $$ % 800)) -s "-screen 0 1600x1200x24" \
    paraview --dr --test-script="$here/state_$session.xml" --data-directory="$here" \
    --test-directory="$METROPOLIS_GUI_OUTPUT" --exit \
    > "$METROPOLIS_GUI_OUTPUT/paraview_$session.log" 2>&1 || status=$?
done
cat "$METROPOLIS_GUI_OUTPUT/RESULT_STATE" 2>/dev/null || echo "no RESULT_STATE written"
if [ "$(tail -n 1 "$METROPOLIS_GUI_OUTPUT/RESULT_STATE" 2>/dev/null)" = "passed" ]; then
  exit 0
fi
echo "paraview exited with $status; its logs:" >&2
tail -n 30 "$METROPOLIS_GUI_OUTPUT/paraview_save.log" "$METROPOLIS_GUI_OUTPUT/paraview_load.log" >&2
exit 1
