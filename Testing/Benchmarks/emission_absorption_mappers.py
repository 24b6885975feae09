"""Our EmissionAbsorption picture against VTK's volume mappers: error and time (a benchmark).

Same scene, transfer functions and parallel camera for all (volume_mapper_reference.Frame, the
accumulator's window): per-pixel RMS difference and PSNR of ours against each mapper, as our
N grows and as the mapper's sample distance shrinks, and the time of the first frame and of
the next (camera turned 1 degree) for each mapper and for ours (first: sampling + image;
next: re-projection only), at --resolution (1024x768) and at 4x its pixels.

- the MRI (../shared/data/mni_icbm152_t1_2009a.vti, T1; skipped with a note when absent),
- the tornado (--dimension^3, VelocityMagnitude),
- a tetrahedral mesh: the tornado at --tets-dimension^3, Tetrahedralize (5 per voxel).

The image mappers' reference is the fixed-point mapper at the finest sample distance
(--distances, in grid spacings; 15-bit read-back); the GPU mapper is read back at 8 bits.
The unstructured mappers take the opacity curve alpha as extinction alpha / u
(volume_mapper_reference.OPACITY_AS), so on the mesh ours runs in Density mode with the
curve alpha / u (which is that medium) and is compared with them; ours in Opacity mode is
the image mappers' medium.

PSNR = 10 log10(1 / MSE) over the picture's pixels (values in [0, 1]; alpha and the three
colour channels together). Each time is the best of --repeat (one run where a first frame
takes longer than --single-above seconds).

    xvfb-run -a pvpython Testing/Benchmarks/emission_absorption_mappers.py --plugin build/.../MetropolisSampling.so
"""
import argparse
import csv
import math
import os
import platform
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'Python'))
import volume_mapper_reference as ref  # noqa: E402

from paraview.simple import *  # noqa: F401,F403,E402
from paraview import servermanager as sm  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction  # noqa: E402
from vtkmodules.vtkRenderingCore import vtkColorTransferFunction  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument('--plugin', required=True)
parser.add_argument('--resolution', default='1024x768', help='W x H')
parser.add_argument('--scale', type=int, default=2, help='the second size: scale^2 x the pixels')
parser.add_argument('--dimension', type=int, default=128, help='tornado grid points per axis')
parser.add_argument('--tets-dimension', type=int, default=40)
parser.add_argument('--mri', default=os.path.join(HERE, '..', '..', '..', 'shared', 'data',
                                                  'mni_icbm152_t1_2009a.vti'))
parser.add_argument('--points', default='1000000,4000000,16000000', help='our N, the last timed')
parser.add_argument('--distances', default='2,1,0.5,0.25', help='sample distances in spacings')
parser.add_argument('--repeat', type=int, default=2)
parser.add_argument('--single-above', type=float, default=30.0)
parser.add_argument('--skip', default='', help='comma-separated data sets to leave out')
parser.add_argument('--csv', default=os.path.join(HERE, 'emission_absorption_mappers.csv'))
parser.add_argument('--markdown-only', action='store_true',
                    help='only write the markdown table (beside the CSV) from --csv')
args = parser.parse_args()
FIELDS = ['data', 'resolution', 'what', 'setting', 'reference', 'rms', 'psnr_db', 'first_s',
          'next_s']


def write_markdown(rows, notes=()):
    path = os.path.splitext(args.csv)[0] + '.md'
    lines = ['# EmissionAbsorption against VTK\'s volume mappers',
             '',
             f'`{os.path.basename(__file__)}` ({platform.node()}, {os.cpu_count()} cores; the',
             'machine of volume_mappers_machine.txt: Mesa llvmpipe for the OpenGL mappers, so',
             'their times are CPU times). RMS and PSNR over all pixels, premultiplied colour and',
             'alpha together; "first" = a fresh mapper\'s first frame (ours: sampling + image),',
             '"next" = the camera turned 1 degree (ours: re-projection only).',
             '',
             '| data | image | what | setting | against | RMS | PSNR dB | first s | next s |',
             '|---|---|---|---|---|---:|---:|---:|---:|']
    for r in rows:
        lines.append(f"| {r['data']} | {r['resolution']} | {r['what']} | {r['setting']} "
                     f"| {r['reference']} | {r['rms']} | {r['psnr_db']} | {r['first_s']} "
                     f"| {r['next_s']} |")
    lines += [''] + [f'Note: {n}' for n in notes]
    with open(path, 'w') as f:
        f.write('\n'.join(lines) + '\n')
    return path


if args.markdown_only:
    with open(args.csv) as f:
        print('wrote ' + write_markdown(list(csv.DictReader(f))))
    sys.exit(0)
LoadPlugin(args.plugin, remote=False, ns=globals())

W, H = (int(x) for x in args.resolution.lower().split('x'))
POINTS = [int(x) for x in args.points.split(',')]
DISTANCES = [float(x) for x in args.distances.split(',')]
rows = []


def record(**row):
    rows.append(row)
    print('  ' + ', '.join(f'{k}={v}' for k, v in row.items()), flush=True)


def functions(lo, hi):
    """A ramp of opacity over the upper part of the range and a warm colour map."""
    span = hi - lo
    opacity = [(lo, 0.0), (lo + 0.3 * span, 0.0), (lo + 0.7 * span, 0.05), (hi, 0.2)]
    colors = [(lo + 0.3 * span, 0.2, 0.1, 0.6), (lo + 0.6 * span, 0.9, 0.4, 0.1),
              (hi, 1.0, 1.0, 0.8)]
    return opacity, colors


def vtk_functions(opacity, colors, scale=1.0):
    o = vtkPiecewiseFunction()
    for x, y in opacity:
        o.AddPoint(x, y * scale)
    c = vtkColorTransferFunction()
    for x, r, g, b in colors:
        c.AddRGBPoint(x, r, g, b)
    return c, o


def errors(picture_rgba, reference_rgba):
    mse = float(np.mean((picture_rgba - reference_rgba) ** 2))
    return math.sqrt(mse), (10 * math.log10(1.0 / mse) if mse > 0 else float('inf'))


def frame_for(bounds, w, h):
    centre = [(bounds[2 * a] + bounds[2 * a + 1]) / 2 for a in range(3)]
    size = max(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4])
    return ref.Frame((0.3, -0.4, -1.0), (0, 1, 0), centre, 1.1 * size, w, h)


def ours_pictures(source, array, opacity, colors, unit, mode, n, frame, seed=1):
    """(pictures per frame, sampling s, image s, re-projection s) for N points."""
    pv_opacity = CreatePiecewiseFunction(Points=[v for x, y in opacity for v in (x, y, 0.5, 0.0)])
    lut = GetColorTransferFunction(array + '_ea_bench')
    lut.RGBPoints = [v for p in colors for v in p]
    lut.ColorSpace = 'RGB'
    sampler = MetropolisPointSampler(Input=source, Scalars=['POINTS', array],
                                     TransferFunction=pv_opacity, ColorTransferFunction=lut,
                                     NumberOfPoints=n, Seed=seed, SamplingMethod='Independent',
                                     Classification='PostClassification',
                                     TransferFunctionMode=mode, ScalarOpacityUnitDistance=unit,
                                     MaximumOpacity=0.999)
    start = time.perf_counter()
    sampler.UpdatePipeline()
    sampling = time.perf_counter() - start
    image = ParticleImageAccumulator(Input=OutputPort(sampler, 0),
                                     RenderingModel='EmissionAbsorption',
                                     ViewDirection=list(frame.direction), ViewUp=list(frame.up_hint),
                                     ViewCenter=list(frame.center), ViewHeight=frame.height,
                                     Resolution=[frame.width_px, frame.height_px])
    start = time.perf_counter()
    image.UpdatePipeline()
    accumulate = time.perf_counter() - start
    out = sm.Fetch(image)
    rgba = np.concatenate([
        vtk_to_numpy(out.GetPointData().GetArray('ColorEstimate')).reshape(
            frame.height_px, frame.width_px, 3),
        vtk_to_numpy(out.GetPointData().GetArray('Opacity')).reshape(
            frame.height_px, frame.width_px, 1)], axis=2).astype(float)
    turned = frame.turned(1.0)
    image.ViewDirection = list(turned.direction)
    start = time.perf_counter()
    image.UpdatePipeline()
    reprojection = time.perf_counter() - start
    Delete(image)
    Delete(sampler)
    return rgba, sampling, accumulate, reprojection


def mapper_frames(data, array, colors, opacity, unit, kind, frame, distance):
    """(picture rgba, first s, best next s) of a fresh mapper."""
    firsts, nexts, picture = [], [], None
    for attempt in range(args.repeat):
        scene = ref.Scene(data, array, colors, opacity, unit, kind, frame,
                          sample_distance=distance)
        first = scene.render()
        firsts.append(first.seconds)
        if picture is None:
            picture = first.rgba()
        scene.set_frame(frame.turned(1.0))
        nexts.append(scene.render().seconds)
        scene.close()
        if first.seconds > args.single_above:
            break
    return picture, min(firsts), min(nexts)


def image_case(name, data, array, pv_source):
    lo, hi = data.GetPointData().GetArray(array).GetRange()
    opacity, colors = functions(lo, hi)
    spacing = min(data.GetSpacing())
    unit = 2.0 * spacing  # u: two voxels (the Volume representation's default is ~1 cell)
    c, o = vtk_functions(opacity, colors)
    for factor in (1, args.scale):
        frame = frame_for(data.GetBounds(), W * factor, H * factor)
        size = f'{frame.width_px}x{frame.height_px}'
        print(f'{name} {size}', flush=True)
        pictures = {}
        for kind in ref.IMAGE_MAPPERS:
            for dist in DISTANCES:
                if factor > 1 and dist != 1.0:
                    continue  # the larger image: timings only
                rgba, first, nxt = mapper_frames(data, array, c, o, unit, kind, frame, dist * spacing)
                pictures[kind, dist] = (rgba, first, nxt)
        best = pictures['fixed', min(d for k, d in pictures if k == 'fixed')][0]
        for (kind, dist), (rgba, first, nxt) in pictures.items():
            rms, psnr = errors(rgba, best)
            record(data=name, resolution=size, what=ref.MAPPER_CLASSES[kind].__name__,
                   setting=f'sample distance {dist:g} spacing', reference='fixed finest',
                   rms=f'{rms:.3e}', psnr_db=f'{psnr:.1f}', first_s=f'{first:.3f}',
                   next_s=f'{nxt:.3f}')
        for n in (POINTS if factor == 1 else POINTS[-1:]):
            rgba, sampling, accumulate, reprojection = ours_pictures(
                pv_source, array, opacity, colors, unit, 'Opacity', n, frame)
            for ref_name, reference in (('fixed finest', best),
                                        ('gpu 1 spacing', pictures.get(('gpu', 1.0), (None,))[0])):
                if reference is None:
                    continue
                rms, psnr = errors(rgba, reference)
                record(data=name, resolution=size, what='ours EmissionAbsorption',
                       setting=f'N {n}', reference=ref_name, rms=f'{rms:.3e}',
                       psnr_db=f'{psnr:.1f}', first_s=f'{sampling + accumulate:.3f}',
                       next_s=f'{reprojection:.3f}')


def mesh_case(name, mesh, array, pv_source):
    lo, hi = mesh.GetPointData().GetArray(array).GetRange()
    opacity, colors = functions(lo, hi)
    bounds = mesh.GetBounds()
    unit = 2.0 * (bounds[1] - bounds[0]) / (args.tets_dimension - 1)
    c, o = vtk_functions(opacity, colors)
    for factor in (1, args.scale):
        frame = frame_for(bounds, W * factor, H * factor)
        size = f'{frame.width_px}x{frame.height_px}'
        print(f'{name} {size}', flush=True)
        pictures = {}
        for kind in ref.MESH_MAPPERS:
            pictures[kind] = mapper_frames(mesh, array, c, o, unit, kind, frame, None)
        reference = pictures['raycast'][0]
        for kind, (rgba, first, nxt) in pictures.items():
            rms, psnr = errors(rgba, reference)
            record(data=name, resolution=size, what=ref.MAPPER_CLASSES[kind].__name__,
                   setting='', reference='unstructured ray caster', rms=f'{rms:.3e}',
                   psnr_db=f'{psnr:.1f}', first_s=f'{first:.3f}', next_s=f'{nxt:.3f}')
        # The unstructured mappers' medium: extinction alpha / u, ours in Density mode.
        scaled = [(x, y / unit) for x, y in opacity]
        for n in (POINTS if factor == 1 else POINTS[-1:]):
            rgba, sampling, accumulate, reprojection = ours_pictures(
                pv_source, array, scaled, colors, unit, 'Density', n, frame)
            for ref_name, against in (('unstructured ray caster', reference),
                                      ('projected tetrahedra', pictures['projected'][0])):
                rms, psnr = errors(rgba, against)
                record(data=name, resolution=size,
                       what='ours EmissionAbsorption (Density alpha/u)', setting=f'N {n}',
                       reference=ref_name, rms=f'{rms:.3e}', psnr_db=f'{psnr:.1f}',
                       first_s=f'{sampling + accumulate:.3f}', next_s=f'{reprojection:.3f}')


def only(data, array):
    out = data.NewInstance()
    out.CopyStructure(data)
    out.GetPointData().SetScalars(data.GetPointData().GetArray(array))
    return out


skip = set(args.skip.split(',')) if args.skip else set()
notes = []
if 'mri' not in skip:
    if os.path.exists(args.mri):
        mri = XMLImageDataReader(FileName=[args.mri])
        mri.UpdatePipeline()
        image_case('MRI 197x233x189', only(sm.Fetch(mri), 'T1'), 'T1', mri)
        Delete(mri)
    else:
        notes.append(f'MRI left out: {args.mri} not found')
if 'tornado' not in skip:
    tornado = TornadoSource(Dimensions=[args.dimension] * 3)
    tornado.UpdatePipeline()
    image_case(f'tornado {args.dimension}^3', only(sm.Fetch(tornado), 'VelocityMagnitude'),
               'VelocityMagnitude', tornado)
if 'tets' not in skip:
    small = TornadoSource(Dimensions=[args.tets_dimension] * 3)
    tets = Tetrahedralize(Input=small)
    tets.UpdatePipeline()
    mesh = only(sm.Fetch(tets), 'VelocityMagnitude')
    mesh_case(f'tornado {args.tets_dimension}^3 tetrahedralised ({mesh.GetNumberOfCells()} tets)',
              mesh, 'VelocityMagnitude', tets)

with open(args.csv, 'w', newline='') as f:
    writer = csv.DictWriter(f, fieldnames=FIELDS)
    writer.writeheader()
    writer.writerows(rows)
print(f'\n{platform.node()}, {os.cpu_count()} cores (machine: see volume_mappers_machine.txt)')
print('| data | image | what | setting | against | RMS | PSNR dB | first s | next s |')
print('|---|---|---|---|---|---:|---:|---:|---:|')
for r in rows:
    print(f"| {r['data']} | {r['resolution']} | {r['what']} | {r['setting']} | {r['reference']} "
          f"| {r['rms']} | {r['psnr_db']} | {r['first_s']} | {r['next_s']} |")
for note in notes:
    print('note: ' + note)
print(f'wrote {args.csv} and {write_markdown(rows, notes)}')
