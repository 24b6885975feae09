"""The EmissionAbsorption picture against VTK's volume ray casters, within a derived bound.

    run_xvfb.sh pvpython Testing/Python/test_emission_absorption_mappers.py PLUGIN.so [--mapper-only]

Scene: a 48^3 image data over [-0.5, 0.5]^3 holding two Gaussian blobs (made here with
numpy: no data files), a colour map and an opacity curve peaking at 0.25 (unit distance
u = 0.05: columns of optical depth up to about 1.6, so no mapper's early ray termination at
Alpha ~ 0.99 is reached), an axis-aligned and an oblique camera, 96 x 96 pixels.

Ours: MetropolisPointSampler (independent draws, post-classification, TransferFunctionMode
Opacity: sigma = -ln(1 - min(alpha, 0.999)) / u, the extinction the image ray casters
integrate, see volume_mapper_reference.OPACITY_AS) and ParticleImageAccumulator with
RenderingModel EmissionAbsorption in the mappers' window.

Mappers: vtkFixedPointVolumeRayCastMapper (15-bit read-back) and vtkGPUVolumeRayCastMapper
(8-bit read-back; it runs under Xvfb on Mesa llvmpipe, checked by
test_volume_mapper_reference.py, so it is in: if it cannot render the test fails). The
unstructured mappers integrate another medium (alpha / u as extinction) and are compared in
Testing/Benchmarks/emission_absorption_mappers.py only.

The bound, per picture (alpha, and the three colour channels together), over the pixels
where either picture has Alpha > 0.005:
    mean (ours - mapper(d/2))^2 <= k^2 mean(noise^2 + mapper_err^2 + footprint^2 + q^2)
- noise^2: half the squared difference of two seeds' pictures (independent estimates of the
  same mean); printed beside the derived Var[Alpha] ~ T^2 tau Delta (tau from the mapper,
  Delta the accumulator's OpticalDepthPerPoint) and checked against it (factor 1.5);
- mapper_err: |mapper(d) - mapper(d/2)|, the error of mapper(d/2) for a first-order method
  (Richardson: e(d/2) = |m(d) - m(d/2)| / (2^p - 1), p = 1; measured p: 0.95-0.99 for the
  fixed-point mapper on a smooth field, test_volume_mapper_reference.py; the GPU mapper's
  differences fall more slowly, p ~ 0.5-0.7, so for it this underestimates by up to
  1 / (2^0.5 - 1) = 2.4: within k);
- footprint: our points average a pixel's area, a ray caster samples its centre:
  (4/3) |box-average 2x2 of mapper(d/2) at 2x the pixels - mapper(d/2)| (the 2 x 2 average's
  own distance from the area mean is a quarter of the centre's for a smooth field);
- q: the read-back's quantisation, 1/(255 sqrt 12) for 8 bits, 1/(32767 sqrt 12) for 15, and
  for the colour our points' 8-bit colours, Alpha / (255 sqrt 12);
- k = 2: the bias terms are estimates good to a factor of about 1.5, and the noise term's
  mean over thousands of pixels is within a few per cent.
Then the same with two plausible bugs, which must exceed the bound by the same k: the
sampler in Density mode instead of Opacity, and the unit distance off by a factor 2; and,
reported only, subtler ones (u off by 10 %, PreClassification).
--mapper-only: only the mapper-side terms (before EmissionAbsorption is in the plugin).
"""
import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import volume_mapper_reference as ref  # noqa: E402

from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction  # noqa: E402
from vtkmodules.vtkRenderingCore import vtkColorTransferFunction  # noqa: E402
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy  # noqa: E402

PLUGIN = sys.argv[1]
MAPPER_ONLY = '--mapper-only' in sys.argv
N_POINTS = 4000000
U = 0.05
K = 2.0
RESOLUTION = 96
MAPPERS = ('fixed', 'gpu')
started = time.perf_counter()
failures = []


def check(condition, message):
    print(('  ok: ' if condition else '  FAIL: ') + message, flush=True)
    if not condition:
        failures.append(message)


# ------------------------------------------------------------------ the scene
n = 48
axis = np.linspace(-0.5, 0.5, n)
X, Y, Z = np.meshgrid(axis, axis, axis, indexing='ij')
field = (np.exp(-((X - 0.1) ** 2 + (Y + 0.05) ** 2 + Z ** 2) / (2 * 0.12 ** 2))
         + 0.7 * np.exp(-((X + 0.15) ** 2 + (Y - 0.12) ** 2 + (Z - 0.1) ** 2) / (2 * 0.08 ** 2)))
grid = vtkImageData()
grid.SetOrigin(-0.5, -0.5, -0.5)
grid.SetSpacing((1.0 / (n - 1),) * 3)
grid.SetDimensions(n, n, n)
scalars = numpy_to_vtk(np.ascontiguousarray(field, dtype=np.float32).ravel(order='F'), deep=1)
scalars.SetName('blobs')
grid.GetPointData().SetScalars(scalars)
SPACING = 1.0 / (n - 1)

OPACITY = [(0.0, 0.0), (0.1, 0.0), (0.6, 0.12), (1.0, 0.25)]
COLORS = [(0.1, 0.1, 0.2, 0.9), (0.4, 0.1, 0.8, 0.4), (0.7, 0.9, 0.8, 0.1), (1.0, 1.0, 0.2, 0.1)]


def vtk_functions():
    opacity = vtkPiecewiseFunction()
    for x, y in OPACITY:
        opacity.AddPoint(x, y)
    colors = vtkColorTransferFunction()
    for x, r, g, b in COLORS:
        colors.AddRGBPoint(x, r, g, b)
    return colors, opacity


CAMERAS = {
    'axis-aligned': ref.Frame((0, 0, -1), (0, 1, 0), (0, 0, 0), 1.2, RESOLUTION, RESOLUTION),
    'oblique': ref.Frame((1, 0.6, -0.8), (0, 1, 0), (0.02, 0, 0), 1.2, RESOLUTION, RESOLUTION),
}
D = SPACING  # the mapper's sample distance d; the reference is d / 2


# ------------------------------------------------------------------ the mapper side
def mapper_terms(kind, frame):
    """The reference picture mapper(d/2), and per pixel the squared error terms of alpha
    and colour (mapper_err^2, footprint^2, q^2)."""
    colors, opacity = vtk_functions()
    coarse = ref.render(grid, 'blobs', colors, opacity, U, kind, frame, sample_distance=D)
    fine = ref.render(grid, 'blobs', colors, opacity, U, kind, frame, sample_distance=D / 2)
    fine2 = ref.render(grid, 'blobs', colors, opacity, U, kind, frame.scaled(2),
                       sample_distance=D / 2)
    area = ref.box_average(fine2.rgba(), 2)
    step = 1.0 / 32767 if fine.readback == 'raw' else 1.0 / 255
    terms = {}
    for name, sl in (('alpha', slice(3, 4)), ('color', slice(0, 3))):
        m_err = (coarse.rgba()[..., sl] - fine.rgba()[..., sl]) ** 2
        foot = (4.0 / 3.0 * (area[..., sl] - fine.rgba()[..., sl])) ** 2
        q = np.full(m_err.shape, 2 * step ** 2 / 12)  # two quantised pictures' difference
        if name == 'color':
            q = q + (fine.alpha[..., None] / 255) ** 2 / 12  # our points' 8-bit colours
        terms[name] = dict(mapper_err=m_err, footprint=foot, q=q)
    return fine, terms


# ------------------------------------------------------------------ our side
def ours(frames, seed, mode='Opacity', unit=U, classification='PostClassification'):
    """Our pictures (premultiplied colour (H, W, 3), alpha (H, W), Delta) for each frame,
    from one sampler run."""
    # MetropolisPointSampler and ParticleImageAccumulator: this script's globals (LoadPlugin).
    from paraview.simple import (CreatePiecewiseFunction, GetColorTransferFunction,
                                 OutputPort, PVTrivialProducer, Delete)
    from paraview import servermanager as sm
    producer = PVTrivialProducer()
    producer.GetClientSideObject().SetOutput(grid)
    producer.UpdatePipeline()
    opacity = CreatePiecewiseFunction(Points=[v for x, y in OPACITY for v in (x, y, 0.5, 0.0)])
    lut = GetColorTransferFunction('blobs')
    lut.RGBPoints = [v for point in COLORS for v in point]
    lut.ColorSpace = 'RGB'
    sampler = MetropolisPointSampler(Input=producer, Scalars=['POINTS', 'blobs'],
                                     TransferFunction=opacity, ColorTransferFunction=lut,
                                     NumberOfPoints=N_POINTS, Seed=seed,
                                     SamplingMethod='Independent',
                                     Classification=classification,
                                     TransferFunctionMode=mode, ScalarOpacityUnitDistance=unit,
                                     MaximumOpacity=0.999)
    pictures = {}
    for name, frame in frames.items():
        image = ParticleImageAccumulator(Input=OutputPort(sampler, 0),
                                         RenderingModel='EmissionAbsorption',
                                         ViewDirection=list(frame.direction),
                                         ViewUp=list(frame.up_hint),
                                         ViewCenter=list(frame.center), ViewHeight=frame.height,
                                         Resolution=[frame.width_px, frame.height_px])
        image.UpdatePipeline()
        out = sm.Fetch(image)
        W, H = frame.width_px, frame.height_px
        assert out.GetDimensions()[:2] == (W, H), out.GetDimensions()
        color = vtk_to_numpy(out.GetPointData().GetArray('ColorEstimate')).reshape(H, W, 3)
        alpha = vtk_to_numpy(out.GetPointData().GetArray('Opacity')).reshape(H, W)
        delta = out.GetFieldData().GetArray('OpticalDepthPerPoint').GetValue(0)
        pictures[name] = (np.array(color, dtype=float), np.array(alpha, dtype=float), delta)
        Delete(image)
    Delete(sampler)
    Delete(producer)
    return pictures


def mean_over(mask, values):
    values = values.reshape(mask.shape + (-1,))
    return float(values[mask].mean())


# ------------------------------------------------------------------ the comparison
references = {}
for camera, frame in CAMERAS.items():
    for kind in MAPPERS:
        fine, terms = mapper_terms(kind, frame)
        references[camera, kind] = (fine, terms)
        lit = fine.alpha > 0.005
        tau = -np.log(np.maximum(1.0 - fine.alpha, 1e-6))
        print(f'{camera:12s} {kind:5s}: peak Alpha {fine.alpha.max():.3f}, peak tau '
              f'{tau.max():.2f}, lit pixels {int(lit.sum())}; RMS over them of: '
              + ', '.join(f'{p} {t} {math.sqrt(mean_over(lit, terms[p][t])):.2e}'
                          for p in ('alpha', 'color') for t in ('mapper_err', 'footprint', 'q')),
              flush=True)
        # The two ray casters agree with each other within their own error estimates.
    a, b = references[camera, 'fixed'][0], references[camera, 'gpu'][0]
    lit = (a.alpha > 0.005) | (b.alpha > 0.005)
    rms = math.sqrt(mean_over(lit, (a.alpha - b.alpha) ** 2))
    allowed = K * math.sqrt(sum(mean_over(lit, references[camera, k][1]['alpha'][t])
                                for k in MAPPERS for t in ('mapper_err', 'q')))
    check(rms <= allowed, f'{camera}: RMS(fixed - gpu) Alpha {rms:.2e} <= {allowed:.2e}'
                          ' (k x both mappers\' errors)')

if MAPPER_ONLY:
    print(f'\n--mapper-only: {time.perf_counter() - started:.1f} s')
    sys.exit(1 if failures else 0)

from paraview.simple import LoadPlugin  # noqa: E402
LoadPlugin(PLUGIN, remote=False, ns=globals())

seed_a = ours(CAMERAS, seed=1)
seed_b = ours(CAMERAS, seed=2)
bugs = {'Density mode': ours(CAMERAS, seed=3, mode='Density'),
        'unit distance x 2': ours(CAMERAS, seed=3, unit=2 * U)}
# Subtler ones, reported (not asserted): how small a difference the bound still sees.
subtle = {'unit distance x 1.1': ours(CAMERAS, seed=3, unit=1.1 * U),
          'PreClassification': ours(CAMERAS, seed=3, classification='PreClassification')}


def rms_and_bound(camera, kind, picture, label):
    fine, terms = references[camera, kind]
    color, alpha, delta = picture
    # The noise of the correct estimate (two seeds), whatever picture is compared: a bug's
    # picture against the correct one would count the bug as noise.
    color_a, alpha_a, _ = seed_a[camera]
    color_b, alpha_b, _ = seed_b[camera]
    lit = (fine.alpha > 0.005) | (alpha > 0.005)
    results = []
    for part, ours_v, one, other, ref_v in (('alpha', alpha, alpha_a, alpha_b, fine.alpha),
                                            ('color', color, color_a, color_b, fine.color)):
        noise2 = (one - other) ** 2 / 2
        budget = mean_over(lit, noise2) + sum(mean_over(lit, terms[part][t])
                                              for t in ('mapper_err', 'footprint', 'q'))
        rms = math.sqrt(mean_over(lit, (ours_v - ref_v) ** 2))
        results.append((part, rms, K * math.sqrt(budget), math.sqrt(mean_over(lit, noise2))))
    return results


for camera in CAMERAS:
    color, alpha, delta = seed_a[camera]
    fine = references[camera, 'fixed'][0]
    # The derived noise: Var[Alpha] ~ T^2 tau Delta, against the two seeds' difference.
    tau = -np.log(np.maximum(1.0 - fine.alpha, 1e-6))
    lit = fine.alpha > 0.005
    derived = math.sqrt(mean_over(lit, (1.0 - fine.alpha) ** 2 * tau * delta))
    measured = math.sqrt(mean_over(lit, (alpha - seed_b[camera][1]) ** 2 / 2))
    check(derived / 1.5 <= measured <= derived * 1.5,
          f'{camera}: noise of Alpha, two seeds {measured:.2e}, derived T sqrt(tau Delta) '
          f'{derived:.2e} (Delta {delta:.3e})')
    for kind in MAPPERS:
        for part, rms, bound, noise in rms_and_bound(camera, kind, seed_a[camera], 'ours'):
            check(rms <= bound, f'{camera} {kind} {part}: RMS(ours - mapper) {rms:.2e} <= bound '
                                f'{bound:.2e} (k = {K:g}; noise {noise:.2e})')
        for bug, pictures in bugs.items():
            worst = max(rms / bound for part, rms, bound, _ in
                        rms_and_bound(camera, kind, pictures[camera], bug))
            check(worst > 1.0, f'{camera} {kind}: with {bug}, RMS / bound {worst:.1f} > 1 '
                               '(the bug is caught)')
        for bug, pictures in subtle.items():
            worst = max(rms / bound for part, rms, bound, _ in
                        rms_and_bound(camera, kind, pictures[camera], bug))
            print(f'  (reported) {camera} {kind}: with {bug}, RMS / bound {worst:.2f}')


elapsed = time.perf_counter() - started
print(f'\n{elapsed:.1f} s')
print('FAILED:\n  ' + '\n  '.join(failures) if failures else 'OK')
sys.exit(1 if failures else 0)
