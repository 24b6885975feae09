#!/bin/sh
# Plays ParaView test-player scripts (XML) in the real ParaView GUI under a virtual X
# server, each in a fresh ParaView, with the plugin found through PV_PLUGIN_PATH as
# ./setup.sh gui does; the scripts' Python checks write RESULT_<NAME> into the output
# folder. Pass if it ends with 'passed'.
#   run_gui_player.sh <plugin.so> <output folder> <NAME> <script.xml> [<script.xml> ...]
# GuiRoute (route.xml: the route from an opened volume to a picture that follows the
# camera), GuiDisplayPanel (panel.xml: the display settings, the legend) and
# GuiStateOpacityLink (state_save.xml then state_load.xml: the Color Map Editor's link
# across a state file) use it.
set -u
plugin="$1"; output="$2"; name="$3"; shift 3
here=$(cd "$(dirname "$0")" && pwd)
export METROPOLIS_GUI_OUTPUT="$output"
export METROPOLIS_TESTING_PYTHON="$here/../Python"
export METROPOLIS_GUI_SCRIPTS="$here"
rm -rf "$METROPOLIS_GUI_OUTPUT"
mkdir -p "$METROPOLIS_GUI_OUTPUT"
export PV_PLUGIN_PATH
PV_PLUGIN_PATH=$(dirname "$plugin")
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
status=0
for script in "$@"; do
  log="$METROPOLIS_GUI_OUTPUT/paraview_$(basename "$script" .xml).log"
  xvfb-run -a -n $((100 + $$ % 800)) -s "-screen 0 1600x1200x24" \
    paraview --dr --test-script="$here/$script" --data-directory="$here" \
    --test-directory="$METROPOLIS_GUI_OUTPUT" --exit > "$log" 2>&1 || status=$?
done
result="$METROPOLIS_GUI_OUTPUT/RESULT_$name"
cat "$result" 2>/dev/null || echo "no RESULT_$name written"
if [ "$(tail -n 1 "$result" 2>/dev/null)" = "passed" ]; then
  exit 0
fi
echo "paraview exited with $status; its logs:" >&2
for script in "$@"; do
  tail -n 30 "$METROPOLIS_GUI_OUTPUT/paraview_$(basename "$script" .xml).log" >&2
done
exit 1
