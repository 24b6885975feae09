"""EmissionAbsorption on the MRI cut into tetrahedra (the issue's 5.34M-cell case) against
VTK's unstructured-grid mappers: the first frame and the next (the camera turned 1 degree)
of vtkUnstructuredGridVolumeRayCastMapper and vtkProjectedTetrahedraMapper, and ours
(sampling + picture, then re-projection) at several N, with the RMS difference of each
picture from the unstructured ray caster's (premultiplied colour and alpha, [0, 1]).

    xvfb-run -a -s "-screen 0 1600x1200x24" pvpython Testing/Benchmarks/emission_absorption_tetrahedra.py \\
        --plugin build/.../MetropolisSampling.so [--data ../shared/data/mni_icbm152_t1_2009a.vti]
        [--shrink 2] [--points 1000000,4000000,16000000] [--resolution 1024x768]

The MRI is resampled to 1 / shrink of its points per axis (ResampleToImage) and
Tetrahedralize'd (5 tetrahedra a voxel: 5.34M at shrink 2). Both unstructured mappers read
the opacity curve as extinction alpha / u, so ours runs in Transfer Function Mode
UnstructuredOpacity. Mesa llvmpipe under Xvfb: the OpenGL mapper's times are CPU times.
"""
import argparse
import math
import os
import sys
import time

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkRenderingCore import vtkColorTransferFunction

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'Python'))
import volume_mapper_reference as ref  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument('--plugin', required=True)
parser.add_argument('--data', default=os.path.join(HERE, '..', '..', '..', 'shared', 'data',
                                                   'mni_icbm152_t1_2009a.vti'))
parser.add_argument('--shrink', type=int, default=2)
parser.add_argument('--points', default='1000000,4000000,16000000')
parser.add_argument('--resolution', default='1024x768')
parser.add_argument('--skip-raycast', action='store_true', help='leave the slow ray caster out')
args = parser.parse_args()
LoadPlugin(args.plugin, remote=False, ns=globals())
W, H = (int(v) for v in args.resolution.split('x'))

reader = XMLImageDataReader(FileName=[args.data])
reader.UpdatePipeline()
dims = [int(math.ceil(d / args.shrink)) for d in sm.Fetch(reader).GetDimensions()]
resampled = ResampleToImage(Input=reader, SamplingDimensions=dims)
tets = Tetrahedralize(Input=resampled)
start = time.perf_counter()
tets.UpdatePipeline()
grid = sm.Fetch(tets)
print(f'MRI at {dims}: {grid.GetNumberOfCells()} tetrahedra '
      f'(made in {time.perf_counter() - start:.1f} s)', flush=True)
array = 'T1'
lo, hi = grid.GetPointData().GetArray(array).GetRange()
span = hi - lo
opacity = [(lo, 0.0), (lo + 0.3 * span, 0.0), (lo + 0.7 * span, 0.05), (hi, 0.2)]
colors = [(lo + 0.3 * span, 0.2, 0.1, 0.6), (lo + 0.6 * span, 0.9, 0.4, 0.1), (hi, 1.0, 1.0, 0.8)]
unit = 2.0 * args.shrink
vtk_opacity = vtkPiecewiseFunction()
for x, y in opacity:
    vtk_opacity.AddPoint(x, y)
vtk_colors = vtkColorTransferFunction()
for x, r, g, b in colors:
    vtk_colors.AddRGBPoint(x, r, g, b)
b = grid.GetBounds()
centre = [(b[2 * a] + b[2 * a + 1]) / 2 for a in range(3)]
size = max(b[1] - b[0], b[3] - b[2], b[5] - b[4])
frame = ref.Frame((0.3, -0.4, -1.0), (0, 1, 0), centre, 1.1 * size, W, H)


def mapper(kind):
    scene = ref.Scene(grid, array, vtk_colors, vtk_opacity, unit, kind, frame)
    first = scene.render()
    scene.set_frame(frame.turned(1.0))
    second = scene.render()
    scene.close()
    print(f'{kind}: first {first.seconds:.2f} s, next {second.seconds:.2f} s', flush=True)
    return first.rgba(), first.seconds, second.seconds


pictures = {}
if not args.skip_raycast:
    pictures['raycast'] = mapper('raycast')
pictures['projected'] = mapper('projected')
reference = pictures['raycast'][0] if 'raycast' in pictures else pictures['projected'][0]


def rms(a, b):
    return float(np.sqrt(np.mean((a - b) ** 2)))


if 'raycast' in pictures:
    print(f'projected tetrahedra vs the ray caster: RMS {rms(pictures["projected"][0], reference):.4f}')
pv_opacity = CreatePiecewiseFunction(Points=[v for x, y in opacity for v in (x, y, 0.5, 0.0)])
lut = GetColorTransferFunction(array + '_tets_bench')
lut.RGBPoints = [v for p in colors for v in p]
lut.ColorSpace = 'RGB'
for n in (int(v) for v in args.points.split(',')):
    sampler = MetropolisPointSampler(Input=tets, Scalars=['POINTS', array],
                                     TransferFunction=pv_opacity, ColorTransferFunction=lut,
                                     NumberOfPoints=n, Seed=1, SamplingMethod='Independent',
                                     Classification='PostClassification',
                                     TransferFunctionMode='UnstructuredOpacity',
                                     ScalarOpacityUnitDistance=unit)
    start = time.perf_counter()
    sampler.UpdatePipeline()
    sampling = time.perf_counter() - start
    image = ParticleImageAccumulator(Input=sampler, RenderingModel='EmissionAbsorption',
                                     ViewDirection=list(frame.direction),
                                     ViewUp=list(frame.up_hint), ViewCenter=list(frame.center),
                                     ViewHeight=frame.height, Resolution=[W, H])
    start = time.perf_counter()
    image.UpdatePipeline()
    picture = time.perf_counter() - start
    out = sm.Fetch(image)
    rgba = np.concatenate([
        vtk_to_numpy(out.GetPointData().GetArray('ColorEstimate')).reshape(H, W, 3),
        vtk_to_numpy(out.GetPointData().GetArray('Opacity')).reshape(H, W, 1)], axis=2)
    image.ViewDirection = list(frame.turned(1.0).direction)
    start = time.perf_counter()
    image.UpdatePipeline()
    reprojection = time.perf_counter() - start
    print(f'ours N {n}: sampling {sampling:.2f} s + picture {picture:.2f} s, next '
          f'{reprojection:.2f} s; RMS from the reference {rms(rgba, reference):.4f}', flush=True)
    Delete(image)
    Delete(sampler)
