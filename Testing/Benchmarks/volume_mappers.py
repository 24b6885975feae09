"""VTK's own volume mappers against Metropolis sampling, same scene, same image size.

The user's alternative to this plugin is one of VTK's volume mappers. This script times
them on the default scene (the tornado, VelocityMagnitude, the project's funnel transfer
function: opacity 0 below 0.2 rising to 1 at 0.32), rendered offscreen at the
accumulator's resolution with a parallel projection along -z:

- image data (--dimension^3): vtkFixedPointVolumeRayCastMapper (CPU, multi-threaded),
  vtkSmartVolumeMapper and vtkGPUVolumeRayCastMapper (OpenGL: under Xvfb these run on
  Mesa's software rasteriser, llvmpipe, so their times are CPU times too);
- tetrahedra (the tornado at --tets-dimension^3, Tetrahedralize: 5 per voxel):
  vtkUnstructuredGridVolumeRayCastMapper, vtkProjectedTetrahedraMapper (OpenGL) and
  vtkUnstructuredGridVolumeZSweepMapper;
- for reference, in the same run, this plugin: MetropolisPointSampler (10M points on the
  grid, --tets-points on the tetrahedra) and ParticleImageAccumulator with the three
  models, and re-projection (a new ViewDirection; the sampler is not re-run).

"First render" is a fresh mapper's first frame (it includes the mapper's set-up: for the
GPU mapper the texture upload, for the unstructured ray caster its cell structures);
"next render" is a frame after the camera turned by 1 degree (Azimuth), so the mapper
really renders again. Each is the best of --repeat. For ours, "first" is sampling plus
the model's image and "next" is re-projection with that model. Ratios are the mapper's
time over ours with X-ray (first over sampling + X-ray, next over X-ray re-projection).

    xvfb-run -a pvpython Testing/Benchmarks/volume_mappers.py --plugin build/.../MetropolisSampling.so
"""
import argparse
import csv
import math
import os
import sys
import platform
import subprocess
import time

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm

import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (the OpenGL factories)
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction, vtkUnstructuredGrid
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer,
                                         vtkRenderWindow, vtkVolume, vtkVolumeProperty)
from vtkmodules.vtkRenderingVolume import (vtkFixedPointVolumeRayCastMapper,
                                           vtkGPUVolumeRayCastMapper,
                                           vtkProjectedTetrahedraMapper,
                                           vtkUnstructuredGridVolumeRayCastMapper,
                                           vtkUnstructuredGridVolumeZSweepMapper)
from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkSmartVolumeMapper

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument('--plugin', required=True, help='path of MetropolisSampling.so')
parser.add_argument('--dimension', type=int, default=256, help='grid points per axis')
parser.add_argument('--resolution', type=int, default=256, help='image width and height')
parser.add_argument('--tets-dimension', type=int, default=56,
                    help='grid points per axis before tetrahedralising (56: 0.83M tetrahedra)')
parser.add_argument('--points', type=int, default=10000000, help='our points on the grid')
parser.add_argument('--tets-points', type=int, default=2000000,
                    help='our points on the tetrahedra')
parser.add_argument('--csv', default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                  'volume_mappers.csv'))
parser.add_argument('--repeat', type=int, default=3, help='best of this many')
parser.add_argument('--single-above', type=float, default=60.0,
                    help='a first render longer than this many seconds is not repeated')
parser.add_argument('--skip', nargs='*', default=[],
                    help='mapper class names not to run (e.g. vtkUnstructuredGridVolumeZSweepMapper)')
parser.add_argument('--skip-reason', default='--skip',
                    help='why, for the CSV (e.g. "first render > 200 s, stopped")')
parser.add_argument('--images', default='', help='folder for a PNG of each mapper (checks)')
args = parser.parse_args()
LoadPlugin(args.plugin, remote=False, ns=globals())

FUNNEL = [0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0]
MODELS = ('XRay', 'Illuminant', 'AttenuatedIlluminant')
R = args.resolution
rows = []


def only_magnitude(data, kind):
    """A copy holding only VelocityMagnitude, as the active point scalars."""
    out = vtkImageData() if kind == 'image' else vtkUnstructuredGrid()
    out.CopyStructure(data)
    out.GetPointData().SetScalars(data.GetPointData().GetArray('VelocityMagnitude'))
    return out


# ---------------------------------------------------------------- VTK's volume mappers
def volume_property():
    opacity = vtkPiecewiseFunction()
    for x, y in ((0.0, 0.0), (0.2, 0.0), (0.32, 1.0)):
        opacity.AddPoint(x, y)
    colour = vtkColorTransferFunction()  # jet over the funnel, as in default_scene.py
    for x, rgb in ((0.2, (0, 0, 0.5)), (0.23, (0, 0, 1)), (0.26, (0, 1, 1)),
                   (0.29, (1, 1, 0)), (0.32, (1, 0, 0))):
        colour.AddRGBPoint(x, *rgb)
    prop = vtkVolumeProperty()
    prop.SetScalarOpacity(opacity)
    prop.SetColor(colour)
    prop.SetInterpolationTypeToLinear()
    prop.ShadeOff()
    return prop


def window():
    renderer = vtkRenderer()
    renderer.SetBackground(0, 0, 0)
    win = vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(R, R)
    win.AddRenderer(renderer)
    return renderer, win


def frame(win):
    """Render and wait for it (reading a pixel back finishes the GL work)."""
    start = time.perf_counter()
    win.Render()
    win.GetZbufferDataAtPoint(0, 0)
    return time.perf_counter() - start


def look_down_z(renderer, data):
    camera = renderer.GetActiveCamera()
    camera.ParallelProjectionOn()
    x0, x1, y0, y1, z0, z1 = data.GetBounds()
    centre = ((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2)
    camera.SetFocalPoint(*centre)
    camera.SetPosition(centre[0], centre[1], centre[2] + 2 * (z1 - z0 + 1))
    camera.SetViewUp(0, 1, 0)
    renderer.ResetCamera()
    # The accumulator's image covers the projected bounds: the same pixels per cell here.
    camera.SetParallelScale((y1 - y0) / 2)
    renderer.ResetCameraClippingRange()


def configure(mapper):
    name = mapper.GetClassName()
    if hasattr(mapper, 'AutoAdjustSampleDistancesOff'):
        mapper.AutoAdjustSampleDistancesOff()  # full quality every frame
    if isinstance(mapper, vtkFixedPointVolumeRayCastMapper):
        mapper.SetSampleDistance(1.0)  # one sample per grid spacing (VTK's default)
        mapper.SetImageSampleDistance(1.0)  # one ray per pixel
    if isinstance(mapper, vtkGPUVolumeRayCastMapper) and not isinstance(mapper, vtkSmartVolumeMapper):
        mapper.SetSampleDistance(1.0)
    if isinstance(mapper, vtkSmartVolumeMapper):
        mapper.SetRequestedRenderModeToDefault()
        mapper.InteractiveAdjustSampleDistancesOff()
    if isinstance(mapper, (vtkUnstructuredGridVolumeRayCastMapper,
                           vtkUnstructuredGridVolumeZSweepMapper)):
        mapper.SetImageSampleDistance(1.0)
    return name


def one_run(factory, data):
    """A fresh window and mapper: (first render, best next render, notes, window)."""
    renderer, win = window()
    mapper = factory()
    name = configure(mapper)
    mapper.SetInputData(data)
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(volume_property())
    renderer.AddVolume(volume)
    look_down_z(renderer, data)
    first = frame(win)
    notes = ''
    if isinstance(mapper, vtkSmartVolumeMapper):
        mode = {0: 'default', 1: 'ray cast (CPU)', 2: 'GPU', 3: 'undefined', 4: 'OSPRay',
                5: 'ANARI'}.get(mapper.GetLastUsedRenderMode(), str(mapper.GetLastUsedRenderMode()))
        notes = f'used {mode}'
    return renderer, win, mapper, first, notes


def check_image(win, label):
    """Fraction of non-black pixels, and a PNG under --images."""
    from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter
    grab = vtkWindowToImageFilter()
    grab.SetInput(win)
    grab.ReadFrontBufferOff()
    grab.Update()
    image = grab.GetOutput()
    scalars = image.GetPointData().GetScalars()
    n = scalars.GetNumberOfTuples()
    comps = scalars.GetNumberOfComponents()
    lit = sum(1 for i in range(0, n, 7) if any(scalars.GetComponent(i, c) > 0 for c in range(min(3, comps))))
    if args.images:
        from vtkmodules.vtkIOImage import vtkPNGWriter
        os.makedirs(args.images, exist_ok=True)
        writer = vtkPNGWriter()
        writer.SetFileName(os.path.join(args.images, label + '.png'))
        writer.SetInputData(image)
        writer.Write()
    return lit / ((n + 6) // 7)


def time_mapper(factory, data, what, data_name, cells, software_gl):
    name = factory.__name__
    if name in args.skip:
        print(f'  {name}: skipped (--skip)', flush=True)
        rows.append(dict(what=name, data=data_name, cells=cells, resolution=f'{R}x{R}',
                         first_render_s='', next_render_s='', notes=f'skipped: {args.skip_reason}'))
        return
    firsts, nexts = [], []
    notes = 'Mesa software GL' if software_gl else 'CPU'
    try:
        for attempt in range(args.repeat):
            renderer, win, mapper, first, extra = one_run(factory, data)
            firsts.append(first)
            camera = renderer.GetActiveCamera()
            nexts_wanted = 0 if attempt else (1 if first > args.single_above else args.repeat)
            for _ in range(nexts_wanted):
                camera.Azimuth(1.0)
                renderer.ResetCameraClippingRange()
                nexts.append(frame(win))
            if attempt == 0:
                lit = check_image(win, data_name.replace(' ', '_').replace('^', '') + '_' + name)
                if extra:
                    notes += '; ' + extra
                notes += f'; {100 * lit:.0f}% of pixels lit'
                if lit == 0.0:
                    notes += ' (BLANK IMAGE: the mapper did not draw)'
                print(f'  {name}: first {first:.3f} s, next {min(nexts):.3f} s, {notes}', flush=True)
            del renderer, win, mapper
            if first > args.single_above:
                notes += f'; first render not repeated (> {args.single_above:g} s)'
                break
    except Exception as error:  # noqa: BLE001
        print(f'{name}: FAILED ({error}); skipped', flush=True)
        rows.append(dict(what=name, data=data_name, cells=cells, resolution=f'{R}x{R}',
                         first_render_s='', next_render_s='', notes=f'failed: {error}'))
        return
    rows.append(dict(what=name, data=data_name, cells=cells, resolution=f'{R}x{R}',
                     first_render_s=round(min(firsts), 4), next_render_s=round(min(nexts), 4),
                     notes=notes))


# ---------------------------------------------------------------- this plugin
def best_update(proxy, repeats):
    vtk_object = proxy.GetClientSideObject()
    best = float('inf')
    for _ in range(repeats):
        vtk_object.Modified()
        start = time.perf_counter()
        vtk_object.Update()  # the proxy's UpdatePipeline would not see Modified()
        best = min(best, time.perf_counter() - start)
    return best


def ours(source, n, data_name, cells):
    sampler = MetropolisPointSampler(Input=source, Scalars=['POINTS', 'VelocityMagnitude'],
                                     TransferFunction=CreatePiecewiseFunction(Points=FUNNEL),
                                     NumberOfPoints=n)
    sampling = best_update(sampler, args.repeat)
    print(f'  MetropolisPointSampler {n} points: {sampling:.3f} s', flush=True)
    for model in MODELS:
        image = ParticleImageAccumulator(Input=OutputPort(sampler, 0), Source=OutputPort(sampler, 1),
                                         RenderingModel=model, Resolution=[R, R])
        image.UpdatePipeline()  # warm: the sampler's output is there
        accumulate = best_update(image, args.repeat)
        dims = image.GetDataInformation().GetExtent()
        assert (dims[1] - dims[0] + 1, dims[3] - dims[2] + 1) == (R, R), dims
        # Re-projection: a new view direction each time (1 degree about y); only the
        # accumulator runs again.
        best = float('inf')
        for k in range(1, args.repeat + 1):
            angle = math.radians(k)
            image.ViewDirection = [math.sin(angle), 0.0, -math.cos(angle)]
            start = time.perf_counter()
            image.UpdatePipeline()
            best = min(best, time.perf_counter() - start)
        rows.append(dict(what=f'Metropolis sampling + {model}', data=data_name, cells=cells,
                         resolution=f'{R}x{R}', first_render_s=round(sampling + accumulate, 4),
                         next_render_s=round(best, 4),
                         notes=f'{n} points; sampling {sampling:.3f} s + image {accumulate:.3f} s; '
                               f'next = re-projection'))
        print(f'  {model}: image {accumulate:.3f} s, re-projection {best:.3f} s', flush=True)
        Delete(image)
    Delete(sampler)


# ---------------------------------------------------------------- the machine
def machine():
    lines = []
    try:
        lscpu = subprocess.run(['lscpu'], capture_output=True, text=True).stdout.splitlines()
        keep = ('Architecture', 'CPU(s):', 'Model name', 'Thread(s) per core', 'Core(s) per socket',
                'Socket(s)', 'CPU max MHz', 'L3')
        lines += [l.strip() for l in lscpu if l.strip().startswith(keep)]
    except OSError:
        pass
    _, win = window()
    win.Render()
    capabilities = win.ReportCapabilities()
    gl = [l.strip() for l in capabilities.splitlines()
          if l.strip().startswith(('OpenGL vendor', 'OpenGL renderer', 'OpenGL version'))]
    return lines, gl


cpu, gl = machine()
software_gl = any('llvmpipe' in l or 'softpipe' in l or 'Software' in l for l in gl)
print('machine:', platform.node(), f'{os.cpu_count()} cores')
for line in cpu + gl:
    print('  ' + line)
print(flush=True)

# The regular grid.
d = args.dimension
tornado = TornadoSource(Dimensions=[d] * 3)
tornado.UpdatePipeline()
grid = only_magnitude(sm.Fetch(tornado), 'image')
cells = grid.GetNumberOfCells()
name = f'tornado {d}^3'
print(f'{name}: {cells} cells, image {R}x{R}', flush=True)
ours(tornado, args.points, name, cells)
for factory, gl_based in ((vtkFixedPointVolumeRayCastMapper, False),
                          (vtkSmartVolumeMapper, True),
                          (vtkGPUVolumeRayCastMapper, True)):
    time_mapper(factory, grid, factory.__name__, name, cells, gl_based and software_gl)
del grid

# The tetrahedra.
d = args.tets_dimension
small = TornadoSource(Dimensions=[d] * 3)
tets = Tetrahedralize(Input=small)
tets.UpdatePipeline()
mesh = only_magnitude(sm.Fetch(tets), 'mesh')
cells = mesh.GetNumberOfCells()
name = f'tornado {d}^3 tetrahedralised'
print(f'{name}: {cells} tetrahedra, image {R}x{R}', flush=True)
ours(tets, args.tets_points, name, cells)
for factory, gl_based in ((vtkUnstructuredGridVolumeRayCastMapper, False),
                          (vtkProjectedTetrahedraMapper, True),
                          (vtkUnstructuredGridVolumeZSweepMapper, False)):
    time_mapper(factory, mesh, factory.__name__, name, cells, gl_based and software_gl)

# Ratios to ours with X-ray on the same data.
reference = {r['data']: r for r in rows if r['what'] == 'Metropolis sampling + XRay'}
for r in rows:
    ref = reference.get(r['data'])
    for key, out in (('first_render_s', 'ratio_first'), ('next_render_s', 'ratio_next')):
        r[out] = round(r[key] / ref[key], 2) if ref and r[key] != '' else ''

print()
print(f'{os.cpu_count()} cores; ' + '; '.join(gl))
print('| what | data | cells | resolution | first render s | next render s '
      '| ratio first / (our sampling + X-ray) | ratio next / (our X-ray re-projection) | notes |')
print('|---|---|---:|---|---:|---:|---:|---:|---|')
for r in rows:
    print(f"| {r['what']} | {r['data']} | {r['cells']} | {r['resolution']} | {r['first_render_s']} "
          f"| {r['next_render_s']} | {r['ratio_first']} | {r['ratio_next']} | {r['notes']} |")

fields = ['what', 'data', 'cells', 'resolution', 'first_render_s', 'next_render_s',
          'ratio_first', 'ratio_next', 'notes']
with open(args.csv, 'w', newline='') as f:
    writer = csv.DictWriter(f, fieldnames=fields)
    writer.writeheader()
    writer.writerows(rows)
machine_file = os.path.splitext(args.csv)[0] + '_machine.txt'
with open(machine_file, 'w') as f:
    f.write(f'{platform.node()}, {os.cpu_count()} cores\n' + '\n'.join(cpu + gl) + '\n')
print(f'\nwrote {args.csv} and {machine_file}')
# A configuration that failed, or a mapper that drew nothing, fails the benchmark (skips
# asked for with --skip do not).
failed = [r['what'] + ' on ' + r['data'] + ': ' + r['notes'] for r in rows
          if str(r['notes']).startswith('failed') or 'BLANK IMAGE' in str(r['notes'])]
if failed:
    print('FAILED:\n  ' + '\n  '.join(failed))
    sys.exit(1)
