#!/bin/sh
# Run the ParaView GUI under a virtual X server: test_gui.py (--script), then the
# multiblock case played as a user would through the widgets (multiblock.xml: the Python
# shell writes a .vtm, the File Open dialog opens it, Apply, the shell runs
# test_gui_multiblock.py), then the refining picture (refine_setup.py, a pause, refine_check.py).
# Pass only if RESULT, RESULT_MULTIBLOCK and RESULT_REFINE all end with 'passed'.
#   run_gui_test.sh <plugin.so> <output folder>
set -u
here=$(cd "$(dirname "$0")" && pwd)
export METROPOLIS_PLUGIN="$1"
export METROPOLIS_GUI_OUTPUT="$2"
export METROPOLIS_MACROS="$here/../../Plugin/Macros"
rm -rf "$METROPOLIS_GUI_OUTPUT"
mkdir -p "$METROPOLIS_GUI_OUTPUT"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
# --dr: no saved settings, so the docks and menus the events use start as in a new install.
# -n: the first display number tried depends on this process, so that another xvfb-run -a
# started at the same moment (another ctest, a mutation run) does not pick the same one.
xvfb-run -a -n $((100 + $$ % 800)) -s "-screen 0 1600x1200x24" \
  paraview --dr --script="$here/test_gui.py" --test-script="$here/multiblock.xml" \
  --data-directory="$here" --test-directory="$METROPOLIS_GUI_OUTPUT" --exit \
  > "$METROPOLIS_GUI_OUTPUT/paraview.log" 2>&1
status=$?
passed=yes
for result in RESULT RESULT_MULTIBLOCK RESULT_REFINE; do
  cat "$METROPOLIS_GUI_OUTPUT/$result" 2>/dev/null || echo "no $result written"
  if [ "$(tail -n 1 "$METROPOLIS_GUI_OUTPUT/$result" 2>/dev/null)" != "passed" ]; then
    passed=no
  fi
done
if [ $passed = yes ]; then
  exit 0
fi
echo "paraview exited with $status; its log:" >&2
tail -n 40 "$METROPOLIS_GUI_OUTPUT/paraview.log" >&2
exit 1
