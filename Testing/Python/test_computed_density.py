"""Port 1's computed Density in ParaView (issue 28): a volume that draws by blocks stores no
rho, and its Density Field's Density computes it from the scalars when read
(Filters/MetropolisComputedDensity.h). What a ParaView user does with port 1 must work as
with stored floats, in the builtin session and as a client of a 1-rank pvserver (both
rendering sides):

- the data information: Density's range is the stored floats' (from the range cache), and
  the port's memory is the input's, not 4 bytes a vertex more;
- fetched to the client, sliced, clipped, saved and read back: the stored floats' values;
- shown as a Slice coloured by Density and as a Volume: the stored floats' pictures,
  pixel for pixel, the colour map over the stored range (the Volume representation asks
  for raw memory: the array makes floats of its own then);
- the points are those of the same volume with its scalars stored (BlockDrawMinimumVertices
  above the volume: the stored InPlace layout, drawn by mass: not compared point for point,
  but their count and TotalMass).

    pvpython test_computed_density.py <plugin.so> [--connect PORT --render client|remote]
"""
import argparse
import os
import sys
import tempfile

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm

parser = argparse.ArgumentParser()
parser.add_argument('plugin')
parser.add_argument('--connect', type=int, default=0)
parser.add_argument('--render', choices=('client', 'remote'), default='client')
args = parser.parse_args()
if args.connect:
    Connect('localhost', args.connect)
    LoadPlugin(args.plugin, remote=True, ns=globals())
LoadPlugin(args.plugin, remote=False, ns=globals())
import metropolis_sampling  # noqa: E402,F401  (its exit hook deletes the views)
SESSION = 'client, %s rendering' % args.render if args.connect else 'builtin'
failures = []


def check(condition, text):
    print(('ok   ' if condition else 'FAIL ') + '[%s] ' % SESSION + text, flush=True)
    if not condition:
        failures.append(text)


FUNNEL = [0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0]
D = 40
tornado = TornadoSource(Dimensions=[D, D, D])
computed = MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                  TransferFunction=CreatePiecewiseFunction(Points=FUNNEL),
                                  NumberOfPoints=50000, Seed=5, SamplingMethod='Independent',
                                  BlockDrawMinimumVertices=0)
stored = MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                TransferFunction=CreatePiecewiseFunction(Points=FUNNEL),
                                NumberOfPoints=50000, Seed=5, SamplingMethod='Independent')
computed.UpdatePipeline()
stored.UpdatePipeline()
points = sm.Fetch(computed)
check(points.GetFieldData().GetAbstractArray('DensityStorage').GetValue(0) == 'Computed',
      'the volume drawn by blocks stores no rho (DensityStorage Computed)')
check(sm.Fetch(stored).GetFieldData().GetAbstractArray('DensityStorage').GetValue(0) == 'InPlace',
      'the same volume below the threshold stores rho (InPlace)')
check(points.GetNumberOfPoints() == 50000, 'the points drawn')
mass = [sm.Fetch(s).GetFieldData().GetArray('TotalMass').GetValue(0) for s in (computed, stored)]
check(abs(mass[0] - mass[1]) <= 1e-12 * mass[1], 'the same TotalMass %r' % mass)

# The data information.
info = [s.GetDataInformation(1) for s in (computed, stored)]
ranges = [i.GetPointDataInformation().GetArrayInformation('Density').GetComponentRange(0)
          for i in info]
check(ranges[0] == ranges[1], "port 1's Density range, from the range cache %r" % (ranges,))
memory = [i.GetMemorySize() for i in info]  # KiB
floats = D ** 3 * 4 // 1024
check(memory[1] - memory[0] >= floats - 2,
      "port 1's memory: 4 bytes a vertex less (%d KiB against %d)" % tuple(memory))


def values(data, name='Density'):
    array = data.GetPointData().GetArray(name)
    return [array.GetTuple1(i) for i in range(array.GetNumberOfTuples())] if array else None


# Fetched, sliced, clipped: the stored floats' values.
fields = [sm.Fetch(s, idx=1) for s in (computed, stored)]
check(values(fields[0]) == values(fields[1]), "port 1's Density fetched: the stored floats")
for name, make in (('slice', lambda s: Slice(Input=OutputPort(s, 1), SliceType='Plane')),
                   ('clip', lambda s: Clip(Input=OutputPort(s, 1), ClipType='Plane')),
                   ('extract subset', lambda s: ExtractSubset(Input=OutputPort(s, 1),
                                                              VOI=[3, 30, 5, 20, 0, 39]))):
    outputs = []
    for s in (computed, stored):
        f = make(s)
        if name == 'clip':
            f.ClipType.Origin = [D / 2.0, D / 2.0, D / 2.0]
        elif name == 'slice':
            f.SliceType.Origin = [D / 2.0, D / 2.0, D / 2.0]
        f.UpdatePipeline()
        outputs.append(values(sm.Fetch(f)))
    check(outputs[0] is not None and len(outputs[0]) > 0 and outputs[0] == outputs[1],
          'port 1 through %s: the stored floats (%d values)' % (name, len(outputs[0] or [])))

# Saved and read back.
folder = tempfile.mkdtemp()
path = os.path.join(folder, 'field.vti')
SaveData(path, proxy=OutputPort(computed, 1))
back = XMLImageDataReader(FileName=[path])
back.UpdatePipeline()
check(values(sm.Fetch(back)) == values(fields[1]), 'port 1 saved and read back: the stored floats')

# Shown as a Slice and as a Volume, coloured by Density.
view = CreateRenderView()
view.ViewSize = [200, 160]
view.Background = [0.0, 0.0, 0.0]
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
if args.connect:
    view.RemoteRenderThreshold = 1e9 if args.render == 'client' else 0.0
from vtkmodules.vtkIOImage import vtkPNGReader  # noqa: E402


def shoot(name):
    """The view's pixels (RGB) as a list, and how many are lit."""
    shot = os.path.join(folder, name + '.png')
    SaveScreenshot(shot, view, ImageResolution=[200, 160])
    reader = vtkPNGReader()
    reader.SetFileName(shot)
    reader.Update()
    image = reader.GetOutput().GetPointData().GetScalars()
    pixels = [image.GetTuple(i)[:3] for i in range(image.GetNumberOfTuples())]
    return pixels, sum(1 for p in pixels if max(p) > 10)


# The view's first screenshot differs from later ones of the same scene (939 pixels of a
# Slice of the stored floats shot twice): one is taken first and thrown away.
warm = Show(OutputPort(stored, 1), view)
warm.SetRepresentationType('Slice')
Render(view)
shoot('warm-up')
Hide(OutputPort(stored, 1), view)
for representation in ('Slice', 'Volume'):
    shots = []
    for s in (computed, stored):
        display = Show(OutputPort(s, 1), view)
        display.SetRepresentationType(representation)
        ColorBy(display, ('POINTS', 'Density'))
        display.RescaleTransferFunctionToDataRange(False, True)
        lut = GetColorTransferFunction('Density')
        check(abs(lut.RGBPoints[0] - ranges[1][0]) < 1e-12 and
              abs(lut.RGBPoints[-4] - ranges[1][1]) < 1e-12,
              '%s: the colour map over the stored range' % representation)
        view.CameraPosition = [D / 2.0, -2.5 * D, D]
        view.CameraFocalPoint = [D / 2.0, D / 2.0, D / 2.0]
        view.CameraViewUp = [0.0, 0.0, 1.0]
        Render(view)
        shots.append(shoot(representation + ('-computed' if s is computed else '-stored')))
        Hide(OutputPort(s, 1), view)
    (computed_pixels, lit), (stored_pixels, stored_lit) = shots
    differ = sum(1 for a, b in zip(computed_pixels, stored_pixels) if a != b)
    check(lit > 500 and differ == 0,
          '%s of port 1 coloured by Density: the stored floats\' picture, pixel for pixel '
          '(%d and %d pixels lit, %d differ)' % (representation, lit, stored_lit, differ))

Delete(view)
del view
print('%d failure(s)' % len(failures) if failures else 'all passed')
if args.connect:
    Disconnect()
sys.exit(1 if failures else 0)
