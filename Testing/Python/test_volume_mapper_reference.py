"""The harness volume_mapper_reference.py against closed forms (pvpython under Xvfb; no plugin).

1. A slab: constant scalar, so constant opacity alpha0 and colour c0, thickness L along the
   view direction, its footprint off-centre in the window (a flipped j or i would move it)
   with its edges a quarter pixel from pixel boundaries (so every pixel centre is clearly
   inside or outside). Inside the footprint Alpha = 1 - (1 - alpha0)^(L/u) = 1 - exp(-tau)
   and C = c0 Alpha (premultiplied), outside 0. Optical depths tau = 0.1, 1, 10, each
   mapper, the image mappers at several sample distances; three cameras (along -z, along +z
   which mirrors right, and a rolled up vector). Reports each mapper's error against the
   closed form, where its footprint lands against the accumulator's pixel mapping, and the
   colour / alpha ratio (premultiplication).
2. A smooth field (a Gaussian blob, opacity linear in the scalar): the image mappers at
   sample distances d, d/2, d/4, d/8; the error's order from the successive differences.

    xvfb-run -a pvpython Testing/Python/test_volume_mapper_reference.py [--full]

Asserts what the harness promises (alignment, premultiplication, closed form within each
mapper's own accuracy); prints the numbers the report quotes. --full adds the finer sample
distances (minutes).
"""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import volume_mapper_reference as ref  # noqa: E402

from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction  # noqa: E402
from vtkmodules.vtkRenderingCore import vtkColorTransferFunction  # noqa: E402
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter  # noqa: E402
from vtkmodules.util.numpy_support import numpy_to_vtk  # noqa: E402

FULL = '--full' in sys.argv
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print('  FAIL: ' + message, flush=True)


def image(origin, spacing, dims, values):
    data = vtkImageData()
    data.SetOrigin(*origin)
    data.SetSpacing(*spacing)
    data.SetDimensions(*dims)
    array = numpy_to_vtk(np.ascontiguousarray(values, dtype=np.float32).ravel(order='F'), deep=1)
    array.SetName('s')
    data.GetPointData().AddArray(array)
    return data


def tetrahedra(data):
    tets = vtkDataSetTriangleFilter()
    tets.SetInputData(data)
    tets.TetrahedraOnlyOn()
    tets.Update()
    return tets.GetOutput()


def constant_functions(alpha0, c0):
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(0.0, alpha0)
    opacity.AddPoint(2.0, alpha0)
    colors = vtkColorTransferFunction()
    colors.AddRGBPoint(0.0, *c0)
    colors.AddRGBPoint(2.0, *c0)
    return colors, opacity


# ------------------------------------------------------------------ 1. the slab
# The window: 2 world units tall, 40 x 40 pixels of 0.05, centred on (0, 0, 0.5). The slab
# x in [-0.4875, 0.6125] (pixel edges 10.25 and 32.25), y in [-0.1375, 0.8375] (17.25 and
# 36.75), z in [0, L]: off-centre towards +x, +y.
L = 1.0
U = 1.0  # ScalarOpacityUnitDistance: alpha0 = 1 - exp(-tau u / L)
X0, X1, Y0, Y1 = -0.4875, 0.6125, -0.1375, 0.8375
slab = image((X0, Y0, 0.0), (0.1, 0.075, 0.1), (12, 14, 11), np.ones((12, 14, 11)))
slab_tets = tetrahedra(slab)
C0 = (1.0, 0.5, 0.25)
FRAMES = {
    'along -z': ref.Frame((0, 0, -1), (0, 1, 0), (0, 0, 0.5), 2.0, 40, 40),
    'along +z': ref.Frame((0, 0, 1), (0, 1, 0), (0, 0, 0.5), 2.0, 40, 40),
    'rolled': ref.Frame((0, 0, -1), (1, 1, 0), (0, 0, 0.5), 2.0, 40, 40),
}


def predicted_mask(frame):
    """Pixels whose centre projects inside the slab's footprint, [j, i]."""
    p = frame.world_points()
    return (p[..., 0] >= X0) & (p[..., 0] <= X1) & (p[..., 1] >= Y0) & (p[..., 1] <= Y1)


def footprint_report(picture, mask, alpha_inside):
    """(pixels lit where the mapping predicts dark, dark where it predicts lit, centroid
    shift in pixels along i and j, lit i and j ranges minus the predicted ones): lit = alpha
    above half the slab's."""
    lit = picture.alpha > 0.5 * alpha_inside
    j, i = np.nonzero(lit)
    pj, pi = np.nonzero(mask)
    if not len(i):
        return int((~lit & mask).sum()), 0, (float('nan'),) * 2, ''
    shift = (i.mean() - pi.mean(), j.mean() - pj.mean())
    ranges = (f'i {i.min() - pi.min():+d}..{i.max() - pi.max():+d} '
              f'j {j.min() - pj.min():+d}..{j.max() - pj.max():+d}')
    return int((lit & ~mask).sum()), int((~lit & mask).sum()), shift, ranges


SAMPLE_DISTANCES = [0.1, 0.05, 0.025, 0.0125] + ([0.00625, 0.003125] if FULL else [])
rows = []
print('1. slab: L = 1, u = 1, c0 = (1, 0.5, 0.25), 40 x 40 pixels of 0.05; errors are the'
      ' largest |mapper - closed form| over pixels whose centre lies at least one pixel inside'
      ' the footprint; outside: largest alpha at least one pixel outside', flush=True)
for tau in (0.1, 1.0, 10.0):
    alpha0 = 1.0 - math.exp(-tau * U / L)
    colors, opacity = constant_functions(alpha0, C0)
    runs = [('fixed', d, 'raw') for d in SAMPLE_DISTANCES] + [('fixed', 0.025, 'framebuffer')]
    runs += [('gpu', d, 'framebuffer') for d in SAMPLE_DISTANCES]
    runs += [('raycast', None, 'framebuffer'), ('projected', None, 'framebuffer')]
    for name, frame in FRAMES.items():
        mask = predicted_mask(frame)
        # Pixels a full pixel away from any edge: a ray caster's edge treatment aside.
        from_edge = np.ones_like(mask)
        for dj in (-1, 0, 1):
            for di in (-1, 0, 1):
                from_edge &= np.roll(np.roll(mask, dj, 0), di, 1) == mask
        inside, outside = mask & from_edge, ~mask & from_edge
        for kind, distance, readback in runs:
            if name != 'along -z' and distance not in (None, 0.025):
                continue  # the other cameras check the mapping, not the sampling
            data = slab if kind in ref.IMAGE_MAPPERS else slab_tets
            # The closed form of the medium this mapper integrates (ref.OPACITY_AS): for
            # the image mappers 1 - (1 - alpha0)^(L / u) = 1 - exp(-tau).
            exact = 1.0 - math.exp(-ref.mapper_extinction(kind, alpha0, U) * L)
            picture = ref.render(data, 's', colors, opacity, U, kind, frame,
                                 sample_distance=distance, readback=readback)
            err_alpha = np.abs(picture.alpha[inside] - exact).max()
            err_color = np.abs(picture.color[inside] - np.array(C0) * exact).max()
            ratio = (picture.color[inside] / picture.alpha[inside][:, None]).mean(axis=0)
            leak = picture.alpha[outside].max()
            wrong_lit, wrong_dark, shift, ranges = footprint_report(picture, mask, exact)
            row = dict(tau=tau, camera=name, mapper=kind, readback=readback, d=distance,
                       exact=exact, err_alpha=err_alpha, err_color=err_color, ratio=ratio,
                       leak=leak, wrong_lit=wrong_lit, wrong_dark=wrong_dark, shift=shift, ranges=ranges,
                       mean_alpha=picture.alpha[inside].mean())
            rows.append(row)
            print(f'  tau {tau:5g} {name:9s} {kind:9s} {readback:11s} d={str(distance):9s}'
                  f' Alpha {row["mean_alpha"]:.5f} (exact {exact:.5f}) |dAlpha| {err_alpha:.2e}'
                  f' |dC| {err_color:.2e} C/Alpha ({ratio[0]:.3f} {ratio[1]:.3f} {ratio[2]:.3f})'
                  f' outside {leak:.1e} lit-not-predicted {wrong_lit} dark-predicted-lit'
                  f' {wrong_dark} centroid shift ({shift[0]:+.2f}, {shift[1]:+.2f}) px, lit ranges'
                  f' against predicted {ranges}', flush=True)

# What the harness promises, per mapper (the tolerances are the mappers' own: see the
# printed errors; 8-bit read-back quantises to 1/255).
# Each mapper's accuracy against its closed form, as measured here (Debian 12, VTK 9.2,
# Mesa llvmpipe), with margin: the fixed-point mapper's 15-bit image is within 2e-3 (its
# per-sample colour quantisation grows as the sample distance shrinks) until early ray
# termination caps Alpha near 0.993; the GPU mapper's 8-bit read-back is within 1/255 except
# where a ray loses its last sample (d = 0.05 here: 19 of 20) and it stops at
# Alpha >= 254/255; the unstructured ray caster is within its 8-bit image; projected
# tetrahedra are 4-13 % low, view-dependent (the mapper's own approximation: a floating-point frame buffer does
# not change it).
ALPHA_TOLERANCE = {'fixed': (3e-3, 0.01), 'gpu': (0.025, 0.005), 'raycast': (8e-3, 8e-3),
                   'projected': (0.08, 0.1)}  # (tau <= 1, tau = 10)
# Footprints: the GPU mapper and projected tetrahedra light exactly the pixels whose centre
# the accumulator's mapping puts inside; the fixed-point mapper loses up to a row or column
# of edge pixels on a side (its image covers the volume's projected bounds rounded
# inwards), the unstructured ray caster is up to a pixel off along i and half a pixel along
# j. A flipped i or j, or a
# half-pixel offset in the harness, moves the footprint by several pixels (it is off-centre)
# or breaks the exact mappers' match.
SHIFT_TOLERANCE = {'fixed': 0.6, 'gpu': 0.01, 'raycast': 1.01, 'projected': 0.01}
for row in rows:
    kind = row['mapper']
    label = f'{kind} {row["readback"]} tau {row["tau"]} {row["camera"]} d {row["d"]}'
    err = row['err_alpha']
    tol = ALPHA_TOLERANCE[kind][0 if row['tau'] <= 1 else 1]
    check(err <= tol, f'{label}: |Alpha - closed form| {err:.2e} > {tol:g}')
    # The fixed-point mapper's colour loses about half a 15-bit step a sample: L / d of them.
    floor = (L / row['d']) * 2.0 ** -15 if kind == 'fixed' and row['readback'] == 'raw' else 0.0
    check(row['err_color'] <= tol + 2e-3 + floor,
          f'{label}: |C - c0 Alpha| {row["err_color"]:.2e}')
    # Premultiplied: C / Alpha = c0. Straight colour would give c0 / Alpha, premultiplied
    # twice c0 Alpha: at tau <= 1 a factor of at least 1.6 either way (not where the
    # fixed-point colour floor reaches 5 % of the colour: d < 0.01 at tau 0.1).
    if row['tau'] <= 1 and floor < 0.05 * 0.25 * row['exact']:
        check(np.allclose(row['ratio'], C0, atol=0.05), f'{label}: C / Alpha {row["ratio"]} != c0')
    if kind != 'raycast':
        check(row['leak'] < 1e-6, f'{label}: alpha {row["leak"]:.2e} outside the footprint')
    shift = SHIFT_TOLERANCE[kind]
    check(abs(row['shift'][0]) <= shift and abs(row['shift'][1]) <= shift,
          f'{label}: footprint moved by {row["shift"]} pixels')
    if kind in ('gpu', 'projected'):
        check(row['wrong_lit'] == 0 and row['wrong_dark'] == 0,
              f'{label}: footprint differs from the accumulator mapping '
              f'({row["wrong_lit"]} + {row["wrong_dark"]} pixels)')

# ------------------------------------------------------------------ 2. a smooth field
print('\n2. smooth field: a Gaussian blob (sigma 0.2) on 48^3 over [-0.5, 0.5]^3, opacity 0.5 s,'
      ' u = 0.2, view oblique; differences between successive halvings of the sample distance'
      ' (RMS over pixels, alpha)', flush=True)
n = 48
axis = np.linspace(-0.5, 0.5, n)
X, Y, Z = np.meshgrid(axis, axis, axis, indexing='ij')
blob = image((-0.5, -0.5, -0.5), (1.0 / (n - 1),) * 3, (n, n, n),
             np.exp(-(X ** 2 + Y ** 2 + Z ** 2) / (2 * 0.2 ** 2)))
opacity = vtkPiecewiseFunction()
opacity.AddPoint(0.0, 0.0)
opacity.AddPoint(1.0, 0.5)
colors = vtkColorTransferFunction()
colors.AddRGBPoint(0.0, 0.0, 0.0, 1.0)
colors.AddRGBPoint(0.5, 0.0, 1.0, 0.0)
colors.AddRGBPoint(1.0, 1.0, 0.0, 0.0)
frame = ref.Frame((1, 0.6, -0.8), (0, 1, 0), (0, 0, 0), 1.4, 64, 64)
spacing = 1.0 / (n - 1)
distances = [spacing * f for f in (8.0, 4.0, 2.0, 1.0, 0.5)] + ([spacing * 0.25] if FULL else [])
orders = {}
for kind in ref.IMAGE_MAPPERS:
    pictures = [ref.render(blob, 's', colors, opacity, 0.2, kind, frame, sample_distance=d)
                for d in distances]
    diffs = [math.sqrt(np.mean((a.alpha - b.alpha) ** 2)) for a, b in zip(pictures, pictures[1:])]
    diffs_c = [math.sqrt(np.mean((a.color - b.color) ** 2)) for a, b in zip(pictures, pictures[1:])]
    ratios = [a / b if b > 0 else float('inf') for a, b in zip(diffs, diffs[1:])]
    orders[kind] = [math.log2(r) for r in ratios]
    print(f'  {kind}: peak alpha {pictures[-1].alpha.max():.4f}; d / spacing: '
          + ', '.join(f'{d / spacing:g}' for d in distances))
    print('    RMS |alpha(d) - alpha(d/2)|: ' + ', '.join(f'{x:.2e}' for x in diffs))
    print('    RMS |C(d) - C(d/2)|:         ' + ', '.join(f'{x:.2e}' for x in diffs_c))
    print('    order log2(ratio):           ' + ', '.join(f'{x:.2f}' for x in orders[kind]),
          flush=True)
# The fixed-point mapper (15-bit read-back) converges: first order at least, its
# differences falling as d halves. (The GPU mapper's 8-bit read-back floors at ~1e-3.)
check(orders['fixed'][0] > 0.8, f'fixed-point mapper: order {orders["fixed"]}, expected >= 1')

# ------------------------------------------------------------------ 3. shading on
# The shading variant renders with every mapper and changes the image mappers' picture
# (the headlight on the blob's gradient); alpha does not depend on shading. The unstructured
# mappers ignore shading: the ray caster's picture is unchanged, projected tetrahedra's
# changes by no more than its own run-to-run variation (up to 4/255: it is not
# deterministic here), so neither is asserted.
print('\n3. shading on (ambient 0.3, diffuse 0.7, specular 0.2, power 10), the blob above', flush=True)
shading = dict(ambient=0.3, diffuse=0.7, specular=0.2, power=10.0)
blob_tets = tetrahedra(image((-0.5, -0.5, -0.5), (1.0 / 15,) * 3, (16, 16, 16),
                             np.exp(-(np.meshgrid(*(np.linspace(-0.5, 0.5, 16),) * 3,
                                                  indexing='ij')[0] ** 2 +
                                      np.meshgrid(*(np.linspace(-0.5, 0.5, 16),) * 3,
                                                  indexing='ij')[1] ** 2) / (2 * 0.2 ** 2))))
small = ref.Frame((1, 0.6, -0.8), (0, 1, 0), (0, 0, 0), 1.4, 48, 48)
for kind in ref.IMAGE_MAPPERS + ref.MESH_MAPPERS:
    data = blob if kind in ref.IMAGE_MAPPERS else blob_tets
    d = spacing if kind in ref.IMAGE_MAPPERS else None
    plain = ref.render(data, 's', colors, opacity, 0.2, kind, small, sample_distance=d)
    lit = ref.render(data, 's', colors, opacity, 0.2, kind, small, sample_distance=d,
                     shading=shading)
    dc = float(np.abs(lit.color - plain.color).max())
    da = float(np.abs(lit.alpha - plain.alpha).max())
    print(f'  {kind}: max |C(shaded) - C(unshaded)| {dc:.3f}, max |dAlpha| {da:.1e}')
    if kind in ('fixed', 'gpu'):
        check(dc > 0.01, f'{kind}: shading on changed nothing ({dc:.3g})')
        check(da < 0.01, f'{kind}: shading changed alpha by {da:.3g}')

print('\nFAILED:\n  ' + '\n  '.join(failures) if failures else '\nOK')
sys.exit(1 if failures else 0)
