#!/bin/sh
# Run the ParaView GUI under a virtual X server with test_gui.py; pass only if the script
# wrote 'passed' as the last line of its RESULT file.
#   run_gui_test.sh <plugin.so> <output folder>
set -u
here=$(cd "$(dirname "$0")" && pwd)
export METROPOLIS_PLUGIN="$1"
export METROPOLIS_GUI_OUTPUT="$2"
export METROPOLIS_MACROS="$here/../../Plugin/Macros"
rm -rf "$METROPOLIS_GUI_OUTPUT"
mkdir -p "$METROPOLIS_GUI_OUTPUT"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
xvfb-run -a -s "-screen 0 1600x1200x24" \
  paraview --script="$here/test_gui.py" --exit > "$METROPOLIS_GUI_OUTPUT/paraview.log" 2>&1
status=$?
cat "$METROPOLIS_GUI_OUTPUT/RESULT" 2>/dev/null
if [ "$(tail -n 1 "$METROPOLIS_GUI_OUTPUT/RESULT" 2>/dev/null)" = "passed" ]; then
  exit 0
fi
echo "paraview exited with $status; its log:" >&2
tail -n 40 "$METROPOLIS_GUI_OUTPUT/paraview.log" >&2
exit 1
