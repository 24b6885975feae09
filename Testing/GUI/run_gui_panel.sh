#!/bin/sh
# The Metropolis Image display settings at the top of the Display section, in the real
# ParaView GUI under a virtual X server, played by ParaView's test player (panel.xml) with
# the plugin found through PV_PLUGIN_PATH: the model's own settings show and hide with the
# Rendering Model, and a grey X-ray picture has no colour legend. Pass if RESULT_PANEL
# ends with 'passed'.
#   run_gui_panel.sh <plugin.so> <output folder>
set -u
here=$(cd "$(dirname "$0")" && pwd)
export METROPOLIS_GUI_OUTPUT="$2"
rm -rf "$METROPOLIS_GUI_OUTPUT"
mkdir -p "$METROPOLIS_GUI_OUTPUT"
export PV_PLUGIN_PATH
PV_PLUGIN_PATH=$(dirname "$1")
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
xvfb-run -a -n $((100 + $$ % 800)) -s "-screen 0 1600x1200x24" \
  paraview --dr --test-script="$here/panel.xml" --data-directory="$here" \
  --test-directory="$METROPOLIS_GUI_OUTPUT" --exit > "$METROPOLIS_GUI_OUTPUT/paraview.log" 2>&1
status=$?
cat "$METROPOLIS_GUI_OUTPUT/RESULT_PANEL" 2>/dev/null || echo "no RESULT_PANEL written"
if [ "$(tail -n 1 "$METROPOLIS_GUI_OUTPUT/RESULT_PANEL" 2>/dev/null)" = "passed" ]; then
  exit 0
fi
echo "paraview exited with $status; its log:" >&2
tail -n 40 "$METROPOLIS_GUI_OUTPUT/paraview.log" >&2
exit 1
