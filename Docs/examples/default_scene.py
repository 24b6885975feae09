"""The main job: sample the built-in default scene and render it with the three models.

The scene is the paper's tornado (Crawfis's procedural field on 256^3 points, Table 1)
with a transfer function that keeps its funnel: density 0 below a velocity magnitude of
0.2, rising linearly to 1 at 0.32. Ten million points, as in the paper, projected along
-z at the grid's x-y size (256x256) under X-ray, illuminant and attenuated illuminant
(a = 50) models: grey and colour-mapped PNGs, the images as .vti, the point cloud as .vtp.

    pvpython Docs/examples/default_scene.py --plugin build/.../MetropolisSampling.so
"""
import argparse
import os
import time

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm
from vtkmodules.vtkCommonCore import vtkLookupTable
from vtkmodules.vtkImagingCore import vtkImageCast, vtkImageMapToColors
from vtkmodules.vtkIOImage import vtkPNGWriter

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument('--plugin', required=True, help='path of MetropolisSampling.so')
parser.add_argument('--dimension', type=int, default=256, help='grid points per axis')
parser.add_argument('--points', type=int, default=10000000, help='number of points')
parser.add_argument('--seed', type=int, default=0)
parser.add_argument('--threads', type=int, default=0, help='0: all cores')
parser.add_argument('--output', default='output', help='folder for the results')
parser.add_argument('--attenuation', type=float, default=50.0, help='a of eq. 7')
parser.add_argument('--no-cloud', action='store_true', help='do not write the point cloud')
args = parser.parse_args()

# The paper's Table 1, tornado 256^3, 10M points: seconds for sampling plus rendering.
PAPER = {'XRay': 7.8, 'Illuminant': 8.0, 'AttenuatedIlluminant': 8.7}


def write_png(image, name, colour):
    """Intensity (0-255) as an 8-bit grey PNG, through a rainbow map (empty = black), or
    the illuminant models' colour image (colour='rgb')."""
    image.GetPointData().SetActiveScalars('RGB' if colour == 'rgb' else 'Intensity')
    if colour == 'rgb':
        last = None
    elif colour:
        table = vtkLookupTable()
        table.SetRange(0.0, 255.0)
        table.SetHueRange(0.667, 0.0)
        table.SetNumberOfTableValues(256)
        table.Build()
        table.SetTableValue(0, 0.0, 0.0, 0.0, 1.0)
        mapper = vtkImageMapToColors()
        mapper.SetLookupTable(table)
        mapper.SetOutputFormatToRGB()
        mapper.SetInputData(image)
        last = mapper
    else:
        cast = vtkImageCast()
        cast.SetOutputScalarTypeToUnsignedChar()
        cast.ClampOverflowOn()
        cast.SetInputData(image)
        last = cast
    writer = vtkPNGWriter()
    writer.SetFileName(name)
    if last is None:
        writer.SetInputData(image)
    else:
        writer.SetInputConnection(last.GetOutputPort())
    writer.Write()

LoadPlugin(args.plugin, remote=False, ns=globals())
os.makedirs(args.output, exist_ok=True)

tornado = TornadoSource(Dimensions=[args.dimension] * 3)
start = time.perf_counter()
tornado.UpdatePipeline()
generated = time.perf_counter() - start

funnel = CreatePiecewiseFunction(Points=[0.0, 0.0, 0.5, 0.0,
                                         0.2, 0.0, 0.5, 0.0,
                                         0.32, 1.0, 0.5, 0.0])
# Colour (beyond the paper): the particles take the array's colour map, so the illuminant
# models also give an RGB image.
colours = GetColorTransferFunction('VelocityMagnitude')
colours.ApplyPreset('Jet', True)
colours.RescaleTransferFunction(0.2, 0.32)
sampler = MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                 TransferFunction=funnel, ColorTransferFunction=colours,
                                 NumberOfPoints=args.points, Seed=args.seed,
                                 NumberOfThreads=args.threads)
start = time.perf_counter()
sampler.UpdatePipeline()
seconds = time.perf_counter() - start


def field(name):
    return sampler.FieldData[name].GetRange()[0]


# One sample set, three images: the accumulators share the sampler's points and take
# the grid (its second output, the cell-mean density) for z_max.
timings = {}
images = {}
for model in PAPER:
    accumulator = ParticleImageAccumulator(Input=OutputPort(sampler, 0),
                                           Source=OutputPort(sampler, 1),
                                           RenderingModel=model,
                                           AttenuationA=args.attenuation,
                                           NumberOfThreads=args.threads)
    start = time.perf_counter()
    accumulator.UpdatePipeline()
    timings[model] = time.perf_counter() - start
    image = sm.Fetch(accumulator)
    stem = os.path.join(args.output, 'tornado_' + model.lower())
    write_png(image, stem + '.png', colour=False)
    write_png(image, stem + '_colour.png', colour=True)
    if image.GetPointData().GetArray('RGB'):
        write_png(image, stem + '_rgb.png', colour='rgb')
    SaveData(stem + '.vti', proxy=accumulator, DataMode='Binary')
    images[model] = (stem, image.GetDimensions())

cloud = os.path.join(args.output, 'tornado_points.vtp')
if not args.no_cloud:
    # Inline binary: files with an appended section do not read back with Debian 12's
    # patched expat (2.5.0+deb12u5).
    SaveData(cloud, proxy=sampler, DataMode='Binary')

points = sampler.GetDataInformation().GetNumberOfPoints()
print(f'scene          tornado {args.dimension}^3 (generated in {generated:.2f} s)')
print(f'points         {points}')
print(f'seconds        {seconds:.2f} (sampling, {os.cpu_count()} cores)')
print(f'points/second  {points / seconds:.3g}')
print(f'acceptance     {field("AcceptanceRate"):.3f}')
print(f'effective n    {field("EffectiveSampleSize"):.4g} (batch means)')
print(f'total mass     {field("TotalMass"):.6g}')
if not args.no_cloud:
    print(f'point cloud    {cloud}')
print()
print(f'model                 image     accumulate  sampling+model  paper (Table 1, one core)')
for model, (stem, dims) in images.items():
    print(f'{model:<21} {dims[0]}x{dims[1]:<5} {timings[model]:8.3f} s  {seconds + timings[model]:10.2f} s'
          f'    {PAPER[model]:.1f} s')
    rgb = f', {stem}_rgb.png' if model != 'XRay' else ''
    print(f'  {stem}.png, {stem}_colour.png{rgb}, {stem}.vti')
print('paper: tornado 256^3, 10M points, sampling plus rendering on one 3.0 GHz Xeon core; '
      f'here {os.cpu_count()} cores')

for model, (stem, dims) in images.items():
    assert dims[:2] == (args.dimension, args.dimension), (model, dims)
    for suffix in ('.png', '_colour.png', '.vti') + (('_rgb.png',) if model != 'XRay' else ()):
        assert os.path.getsize(stem + suffix) > 0, stem + suffix
