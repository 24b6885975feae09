<?xml version="1.0" ?>
<!-- The preview of a large volume in the real GUI (run_gui_player.sh ... PREVIEW preview.xml):
     the Python shell builds a 330^3 tornado (36M vertices) and its sampler shown as a
     Metropolis Image (its default model) and renders once (preview_setup.py: the first picture is the preview the
     GUI's behaviour asked for); the player pauses while the event loop runs (the behaviour
     asks for the full run and renders again, with no click); preview_check.py checks both
     pictures against the numbers behind them. -->
<pqevents>
  <pqevent object="pqClientMainWindow/menubar/menu_View" command="activate" arguments="Python Shell" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/runScriptButton" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/PythonShellRunScriptDialog" command="filesSelected" arguments="$PARAVIEW_DATA_ROOT/preview_setup.py" />
  <pqevent object="pqClientMainWindow" command="pause" arguments="15000" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/runScriptButton" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/PythonShellRunScriptDialog" command="filesSelected" arguments="$PARAVIEW_DATA_ROOT/preview_check.py" />
</pqevents>
