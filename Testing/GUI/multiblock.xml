<?xml version="1.0" ?>
<!-- The multiblock case, played by ParaView's own test player (the test-script option)
     after test_gui.py has run: the Python shell writes the file, the toolbar's Open
     button opens it through the File Open dialog (which picks the reader), Apply in the
     Properties panel loads and shows it, and the shell runs the checks
     (test_gui_multiblock.py). $PARAVIEW_DATA_ROOT is this folder (the data-directory
     option), $PARAVIEW_TEST_ROOT the output folder (the test-directory option). -->
<pqevents>
  <pqevent object="pqClientMainWindow/menubar/menu_View" command="activate" arguments="Python Shell" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/runScriptButton" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/PythonShellRunScriptDialog" command="filesSelected" arguments="$PARAVIEW_DATA_ROOT/write_multiblock.py" />
  <pqevent object="pqClientMainWindow/MainControlsToolbar/actionOpenData" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/FileOpenDialog" command="filesSelected" arguments="$PARAVIEW_TEST_ROOT/two_wavelets.vtm" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/runScriptButton" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/PythonShellRunScriptDialog" command="filesSelected" arguments="$PARAVIEW_DATA_ROOT/test_gui_multiblock.py" />
  <!-- Views that refine: set up, let the event loop run, check (refine_*.py). -->
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/runScriptButton" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/PythonShellRunScriptDialog" command="filesSelected" arguments="$PARAVIEW_DATA_ROOT/refine_setup.py" />
  <pqevent object="pqClientMainWindow" command="pause" arguments="4000" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/runScriptButton" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/PythonShellRunScriptDialog" command="filesSelected" arguments="$PARAVIEW_DATA_ROOT/refine_check.py" />
</pqevents>
