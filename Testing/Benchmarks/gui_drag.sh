#!/bin/bash
# Interactive speed of the Metropolis Image representation (and of ParaView's Volume) in the
# real ParaView GUI while a user drags the mouse in the render view.
#
#   Testing/Benchmarks/gui_drag.sh [MODEL ...]     (default: XRay Illuminant AttenuatedIlluminant Volume)
#
# For each model: a fresh Xvfb (1600x1000x24) + openbox, `paraview --dr` with the plugin
# (PV_PLUGIN_PATH) running gui_drag.py, which opens the MRI, samples 1M points, shows them as
# Metropolis Image coloured by T1 (or the reader as Volume) in a 1024x768 view (layout preview
# mode), sets the model and InteractivePoints (IPOINTS, default 1,000,000: the display's default), and logs every render (frames.tsv).
# Then a real xdotool drag: mousedown, 100 mousemoves over about 3.5 s, mouseup, in the view;
# wait until the view is idle for 4 s, take a screenshot, close everything.
# Results: a table per run and per model (medians) on stdout and in $OUT/summary.md
# (gui_drag_report.py; see its columns).
#
# Environment: PLUGIN (the .so), DATA (the .vti), OUT (default /tmp/gui-drag), POINTS,
# IPOINTS, SIZE (1024x768), STEPS (100), STEP_S (0.035), DX (3 pixels a step), REPEAT (1).
# Per run: $OUT/<model>-r<k>/ (frames.tsv, timerlog.tsv, drag.txt, setup.txt, before/after.png);
# the last run's screenshot of each model: $OUT/<model>.png.
set -u
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
PLUGIN=${PLUGIN:-$ROOT/build/lib/x86_64-linux-gnu/paraview-5.11/plugins/MetropolisSampling/MetropolisSampling.so}
DATA=${DATA:-$ROOT/../shared/data/mni_icbm152_t1_2009a.vti}
[ -f "$DATA" ] || DATA=/work/shared/data/mni_icbm152_t1_2009a.vti
OUT=${OUT:-/tmp/gui-drag}
POINTS=${POINTS:-1000000}
IPOINTS=${IPOINTS:-1000000}
SIZE=${SIZE:-1024x768}
STEPS=${STEPS:-100}
STEP_S=${STEP_S:-0.035}
DX=${DX:-3}
REPEAT=${REPEAT:-1}   # runs of each model, interleaved (the machine's load varies)
# REPS="2 3": redo just those runs (their folders are replaced; the report covers only them)
MODELS=${*:-XRay Illuminant AttenuatedIlluminant Volume}
PYTHON=/usr/bin/python3   # Debian's, which has numpy and PIL

for tool in xdotool import xwininfo openbox Xvfb; do
  command -v $tool >/dev/null || { apt-get install -y xdotool imagemagick x11-utils openbox xvfb >/dev/null || exit 1; break; }
done
$PYTHON -c 'import numpy, PIL' 2>/dev/null || apt-get install -y python3-numpy python3-pil >/dev/null
[ -f "$PLUGIN" ] || { echo "no plugin at $PLUGIN" >&2; exit 1; }
mkdir -p "$OUT"

PIDS=()
cleanup() {
  for pid in "${PIDS[@]}"; do kill "$pid" 2>/dev/null; done
  sleep 1
  for pid in "${PIDS[@]}"; do kill -9 "$pid" 2>/dev/null; done
  PIDS=()
}
trap cleanup EXIT

now() { date +%s.%N; }

run_model() {
  local model=$1 dir=$OUT/$2 disp=:$((70 + RANDOM % 200))
  rm -rf "$dir"; mkdir -p "$dir/home"; chmod 700 "$dir/home"
  echo "== $2 (display $disp, $(uptime | sed 's/.*load/load/'))"
  { git -C "$ROOT" log -1 --format='commit %h %ci'
    ls -l --time-style=+%H:%M:%S "$PLUGIN" | awk '{print "plugin built", $6}'; } >"$dir/build.txt"
  Xvfb $disp -screen 0 1600x1000x24 -nolisten tcp >"$dir/xvfb.log" 2>&1 &
  PIDS+=($!)
  for _ in $(seq 50); do DISPLAY=$disp xdpyinfo >/dev/null 2>&1 && break; sleep 0.2; done
  DISPLAY=$disp HOME=$dir/home openbox >"$dir/openbox.log" 2>&1 &
  PIDS+=($!)
  sleep 1
  DISPLAY=$disp HOME=$dir/home XDG_RUNTIME_DIR=$dir/home PV_PLUGIN_PATH=$(dirname "$PLUGIN") \
    GUI_DRAG_OUT=$dir GUI_DRAG_DATA=$DATA GUI_DRAG_MODEL=$model GUI_DRAG_POINTS=$POINTS \
    GUI_DRAG_IPOINTS=$IPOINTS GUI_DRAG_SIZE=$SIZE GUI_DRAG_PLUGIN=$PLUGIN \
    nice -n 5 timeout 300 paraview --dr --script="$HERE_PY/gui_drag.py" >"$dir/paraview.log" 2>&1 &
  local pv=$!
  PIDS+=($pv)
  export DISPLAY=$disp
  # The main window, maximised by hand (1600x1000).
  local win=""
  for _ in $(seq 120); do
    win=$(xdotool search --onlyvisible --name 'ParaView' 2>/dev/null | head -1)
    [ -n "$win" ] && break; sleep 0.5
  done
  [ -n "$win" ] || { echo "no ParaView window"; cleanup; return 1; }
  xdotool windowmove "$win" 0 0 windowsize "$win" 1600 1000
  for _ in $(seq 240); do
    [ -f "$dir/ready" ] && break
    grep -q Traceback "$dir/paraview.log" && break
    kill -0 $pv 2>/dev/null || break
    sleep 0.5
  done
  [ -f "$dir/ready" ] || { echo "gui_drag.py never got ready"; cat "$dir/paraview.log"; cleanup; return 1; }
  # Dismiss any dialog, let the GUI settle (the resize renders again).
  sleep 4
  import -window root "$dir/before.png"
  # Where the view is: the bounding box of the background colour in the screenshot.
  read -r x0 y0 x1 y1 < <($PYTHON "$HERE_PY/gui_drag_report.py" --locate "$dir/before.png")
  echo "view at $x0,$y0 - $x1,$y1 (window $win)"
  echo "$x0 $y0 $x1 $y1" >"$dir/view_box.txt"
  local cx=$(( (x0 + x1) / 2 - STEPS * DX / 2 )) cy=$(( (y0 + y1) / 2 ))
  xdotool mousemove $cx $cy
  sleep 1
  local down up
  down=$(now)
  # One xdotool process for the whole drag (a process per move is too slow on 2 cores).
  local chain=(mousedown 1)
  for i in $(seq $STEPS); do chain+=(mousemove $((cx + i * DX)) $((cy + i / 4)) sleep "$STEP_S"); done
  xdotool "${chain[@]}"
  up=$(now)
  xdotool mouseup 1
  echo "$down $up" >"$dir/drag.txt"
  # Idle: no new render for 4 s (at most 60 s).
  local last=0 same=0
  for _ in $(seq 300); do
    sleep 0.2
    local n; n=$(wc -l <"$dir/frames.tsv")
    if [ "$n" = "$last" ]; then same=$((same + 1)); else same=0; last=$n; fi
    [ $same -ge 20 ] && break
  done
  import -window root "$dir/after.png"
  cp "$dir/after.png" "$OUT/$model.png"
  uptime >"$dir/uptime.txt"
  cleanup
  unset DISPLAY
}

# A private copy of the helpers: another checkout operation (a stash, a rebase) must not
# swap them under a run.
cp "$HERE/gui_drag.py" "$HERE/gui_drag_report.py" "$OUT/" && HERE_PY=$OUT
RUNS=()
for rep in ${REPS:-$(seq $REPEAT)}; do
  for model in $MODELS; do run_model "$model" "$model-r$rep"; RUNS+=("$model-r$rep"); done
done
$PYTHON "$HERE_PY/gui_drag_report.py" --report "$OUT" "${RUNS[@]}" | tee "$OUT/summary.md"
