"""Runs inside the ParaView application (paraview --script=...), driven by run_deb_test.sh,
with the Debian package installed and nothing loaded by hand: the plugin must be listed
by the application's plugin manager (what Tools > Manage Plugins shows), auto-loaded at
start-up, with auto-load on, the package's version and the installed file, and its
filters must work. Writes RESULT (the last line 'passed') into METROPOLIS_DEB_OUTPUT."""
import os
import traceback

from paraview import servermanager as sm

output = os.environ['METROPOLIS_DEB_OUTPUT']
log = open(os.path.join(output, 'RESULT'), 'w')


def check(condition, text):
    log.write(('ok   ' if condition else 'FAIL ') + text + '\n')
    log.flush()
    if not condition:
        raise AssertionError(text)


try:
    info = sm.vtkSMProxyManager.GetProxyManager().GetPluginManager().GetLocalInformation()
    entries = {info.GetPluginName(i): i for i in range(info.GetNumberOfPlugins())}
    check('MetropolisSampling' in entries, 'listed in the plugin manager: %s' % sorted(entries))
    i = entries['MetropolisSampling']
    check(bool(info.GetPluginLoaded(i)), 'loaded at start-up (status: %s)'
          % info.GetPluginStatusMessage(i))
    # Auto-load as the tracker holds it (what loads the plugin, and what the package's
    # plugin list sets). The dialog's Auto Load box shows the plugin information gathered
    # when the plugin loaded, before ParaView 5.11 sets the flag (vtkPVPluginTracker.cxx:
    # 487-496): it reads unchecked until the session is reset, though the plugin loads.
    from paraview.modules.vtkRemotingCore import vtkPVPluginTracker
    tracker = vtkPVPluginTracker.GetInstance()
    at = [t for t in range(tracker.GetNumberOfPlugins())
          if tracker.GetPluginName(t) == 'MetropolisSampling']
    check(len(at) == 1 and bool(tracker.GetPluginAutoLoad(at[0])), 'auto-load on')
    check(info.GetPluginVersion(i) == os.environ['METROPOLIS_VERSION'],
          'version %s' % info.GetPluginVersion(i))
    check(os.path.realpath(info.GetPluginFileName(i)) ==
          os.path.realpath(os.environ['METROPOLIS_PLUGIN_FILE']),
          'file %s' % info.GetPluginFileName(i))
    from paraview.simple import (CreatePiecewiseFunction, MetropolisPointSampler,  # noqa: E402
                                 TornadoSource)
    sampler = MetropolisPointSampler(Input=TornadoSource(Dimensions=[32] * 3),
                                     Scalars=['POINTS', 'VelocityMagnitude'], NumberOfPoints=5000)
    sampler.TransferFunction = CreatePiecewiseFunction(
        Points=[0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0])
    sampler.UpdatePipeline()
    check(sampler.GetDataInformation().GetNumberOfPoints() == 5000,
          'the filters work: %d points' % sampler.GetDataInformation().GetNumberOfPoints())
    log.write('passed\n')
except Exception:  # noqa: BLE001 - everything goes to RESULT
    log.write(traceback.format_exc())
log.close()
os._exit(0)  # the application has nothing more to do
