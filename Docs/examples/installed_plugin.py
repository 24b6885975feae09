"""The installed plugin loaded by its name, as another team's script would load it.

With the Debian package installed, ParaView lists the plugin (its plugin list is named in
/usr/bin/paraview.conf, auto-load on): pvpython has already loaded it, and
LoadDistributedPlugin('MetropolisSampling') finds it by name. For an install into a
prefix of one's own (cmake --install build --prefix <dir>), give that prefix's plugin
folder to pvpython, which then finds the plugin by name there:

    pvpython --plugin-search-paths=<dir>/lib/x86_64-linux-gnu/paraview-5.11/plugins/MetropolisSampling \
        --force-offscreen-rendering Docs/examples/installed_plugin.py --output <folder>

(--plugin-search-paths takes a list of folders, ended by the next option.)

Then a tornado -> sampler -> accumulator (X-ray) pipeline writes <folder>/xray.vti, and
the script checks it: every point counted in a pixel, the sum of Estimate x pixel area
equal to the sampler's TotalMass. It prints the plugin's name, version and file; with
--version it checks the version against the one given.
"""
import argparse
import os
import sys

from paraview import servermanager as sm
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLImageDataReader

NAME = 'MetropolisSampling'
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument('--output', required=True, help='folder for xray.vti')
parser.add_argument('--points', type=int, default=200000)
parser.add_argument('--dimension', type=int, default=64)
parser.add_argument('--version', help='the version the plugin must report')
parser.add_argument('--expect-file', help='the plugin file it must be loaded from')
parser.add_argument('--expect-registered', action='store_true',
                    help='fail unless ParaView listed and auto-loaded the plugin before this script')
args = parser.parse_args()


def plugin_entry():
    """(loaded, auto-load, version, file) of the plugin as ParaView lists it, or None."""
    info = sm.vtkSMProxyManager.GetProxyManager().GetPluginManager().GetLocalInformation()
    for i in range(info.GetNumberOfPlugins()):
        if info.GetPluginName(i) == NAME:
            return (bool(info.GetPluginLoaded(i)), bool(info.GetAutoLoad(i)),
                    info.GetPluginVersion(i), info.GetPluginFileName(i))
    return None


before = plugin_entry()
if before is None:
    # Not registered (a prefix of one's own): listed by name, then found in the search paths.
    sm.vtkSMProxyManager.GetProxyManager().GetPluginManager().LoadPluginConfigurationXMLFromString(
        '<Plugins><Plugin name="%s" auto_load="0"/></Plugins>' % NAME, sm.ActiveConnection.Session,
        False)
LoadDistributedPlugin(NAME, remote=False, ns=globals())
loaded, autoload, version, filename = plugin_entry()
print('%s %s loaded from %s (auto-load %s)' % (NAME, version, filename, 'on' if autoload else 'off'))
failures = []
if not loaded:
    failures.append('the plugin is not loaded')
if args.expect_registered and not (before and before[0] and before[1]):
    failures.append('ParaView had not listed and auto-loaded the plugin: %r' % (before,))
if args.expect_file and os.path.realpath(filename) != os.path.realpath(args.expect_file):
    failures.append('loaded from %s, expected %s' % (filename, args.expect_file))
if args.version and version != args.version:
    failures.append('version %r, expected %r' % (version, args.version))

tornado = TornadoSource(Dimensions=[args.dimension] * 3)
sampler = MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                 NumberOfPoints=args.points, Seed=1)
sampler.TransferFunction = CreatePiecewiseFunction(
    Points=[0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0])
image = ParticleImageAccumulator(Input=OutputPort(sampler, 0), Source=OutputPort(sampler, 1),
                                 RenderingModel='XRay')
os.makedirs(args.output, exist_ok=True)
path = os.path.join(args.output, 'xray.vti')
SaveData(path, proxy=image)

sampler.UpdatePipeline()
cloud = sm.Fetch(sampler)
mass = cloud.GetFieldData().GetArray('TotalMass').GetValue(0)
reader = vtkXMLImageDataReader()
reader.SetFileName(path)
reader.Update()
written = reader.GetOutput()
count = vtk_to_numpy(written.GetPointData().GetArray('Count'))
estimate = vtk_to_numpy(written.GetPointData().GetArray('Estimate'))
spacing = written.GetSpacing()
integral = float(estimate.sum()) * spacing[0] * spacing[1]
print('%d points, %s image in %s: %d counted, sum of Estimate x pixel area %.12g, TotalMass %.12g'
      % (cloud.GetNumberOfPoints(), 'x'.join(map(str, written.GetDimensions()[:2])), path,
         count.sum(), integral, mass))
if cloud.GetNumberOfPoints() != args.points or int(count.sum()) != args.points:
    failures.append('points: %d drawn, %d counted, %d asked'
                    % (cloud.GetNumberOfPoints(), count.sum(), args.points))
if abs(integral - mass) > 1e-9 * mass:
    failures.append('sum of Estimate x pixel area %r, TotalMass %r' % (integral, mass))
for failure in failures:
    print('FAILED: ' + failure)
print('passed' if not failures else 'failed')
sys.exit(1 if failures else 0)
