<?xml version="1.0" ?>
<!-- preview.xml for the measurement at 1024^3 (Docs/PERFORMANCE.md, issue 28): the same
     steps with a pause of 90 s, which the full run of a 1024^3 volume needs. Not a ctest:
     METROPOLIS_PREVIEW_SIZE=1024 METROPOLIS_SAMPLER_POINTS=10000000 \
       sh Testing/GUI/run_gui_player.sh $P OUT PREVIEW preview_1024.xml -->
<pqevents>
  <pqevent object="pqClientMainWindow/menubar/menu_View" command="activate" arguments="Python Shell" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/runScriptButton" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/PythonShellRunScriptDialog" command="filesSelected" arguments="$PARAVIEW_DATA_ROOT/preview_setup.py" />
  <pqevent object="pqClientMainWindow" command="pause" arguments="90000" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/runScriptButton" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/PythonShellRunScriptDialog" command="filesSelected" arguments="$PARAVIEW_DATA_ROOT/preview_check.py" />
</pqevents>
