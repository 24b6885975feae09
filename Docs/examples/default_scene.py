"""The main job: sample the built-in default scene and render it with the three models.

The scene is the paper's tornado (Crawfis's procedural field on 256^3 points, Table 1)
with a transfer function that keeps its funnel: density 0 below a velocity magnitude of
0.2, rising linearly to 1 at 0.32. Ten million points, as in the paper, projected along
-z at the grid's x-y size (256x256) under X-ray, illuminant and attenuated illuminant
(a = 50) models: grey and colour-mapped PNGs, the images as .vti, the point cloud as .vtp.
Then it checks what it wrote against the numbers: each image (as read back from its .vti)
against a reference formed here, with numpy, from the sampled points themselves, and each
PNG against that reference; it exits with an error if any differs.

    pvpython Docs/examples/default_scene.py --plugin build/.../MetropolisSampling.so
"""
import argparse
import os
import time

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkLookupTable
from vtkmodules.vtkImagingCore import vtkImageCast, vtkImageMapToColors
from vtkmodules.vtkIOImage import vtkPNGReader, vtkPNGWriter
from vtkmodules.vtkIOXML import vtkXMLImageDataReader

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


def rainbow():
    """The colour PNGs' map: Intensity 0-255 blue to red, empty (level 0) black."""
    table = vtkLookupTable()
    table.SetRange(0.0, 255.0)
    table.SetHueRange(0.667, 0.0)
    table.SetNumberOfTableValues(256)
    table.Build()
    table.SetTableValue(0, 0.0, 0.0, 0.0, 1.0)
    return table


def write_png(image, name, colour):
    """Intensity (0-255) as an 8-bit grey PNG, through a rainbow map (empty = black), or
    the illuminant models' colour image (colour='rgb')."""
    image.GetPointData().SetActiveScalars('RGB' if colour == 'rgb' else 'Intensity')
    if colour == 'rgb':
        last = None
    elif colour:
        mapper = vtkImageMapToColors()
        mapper.SetLookupTable(rainbow())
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


# The images against the numbers. A reference image is formed here, with numpy, from the
# sampled points themselves by the models' formulas (Docs/Accumulator.md): the default
# view looks down -z, so right, up and depth are world x, y and z; the plane covers the
# sampler's SourceBounds, cut into W x H pixels, pixel (i, j) holding x0 + i du <= x <
# x0 + (i + 1) du (the far edge to the last pixel). X-ray: Count / N x TotalMass / (du dv);
# illuminant: the mean Density of the pixel's points; attenuated: sum w rho / sum w with
# w = a / ((z_max - z)^2 + a), z_max the top face of the highest cell of positive Density
# in the grid's cell column under the pixel centre (of both columns for a centre on a cell
# face; a pixel whose column has none: the largest z of its points). Intensity = Estimate x 255 / max Estimate; the colour image
# sum rho c (attenuated: w rho c) / Count (sum w) x 255 / max Estimate, rounded.
def pixel_of_points(cloud, shape):
    """Each point's pixel i + W j (in place: 10M points make each temporary 80 MB)."""
    w, h = shape
    b = vtk_to_numpy(cloud.GetFieldData().GetArray('SourceBounds')).astype(np.float64)
    xyz = vtk_to_numpy(cloud.GetPoints().GetData())
    pixel = np.zeros(len(xyz), np.int64)
    f = np.empty(len(xyz))
    for axis, low, step, size, scale in ((1, b[2], (b[3] - b[2]) / h, h, w),
                                         (0, b[0], (b[1] - b[0]) / w, w, 1)):
        f[:] = xyz[:, axis]
        f -= low
        f /= step
        np.floor(f, out=f)
        np.clip(f, 0, size - 1, out=f)
        pixel += f.astype(np.int64) * scale
    return pixel


def reference_image(cloud, grid, model, shape, attenuation, pixel):
    w, h = shape
    b = vtk_to_numpy(cloud.GetFieldData().GetArray('SourceBounds')).astype(np.float64)
    du, dv = (b[1] - b[0]) / w, (b[3] - b[2]) / h
    xyz = vtk_to_numpy(cloud.GetPoints().GetData())
    rho = vtk_to_numpy(cloud.GetPointData().GetArray('Density')).astype(np.float64, copy=False)
    pixels = w * h
    count = np.bincount(pixel, minlength=pixels)
    ref = {'count': count}   # upper case: the accumulator's array of that name
    if model == 'XRay':
        mass = cloud.GetFieldData().GetArray('TotalMass').GetValue(0)
        ref['Count'] = count
        estimate = count / len(rho) * mass / (du * dv)
        weight = norm = None
    elif model == 'Illuminant':
        ref['Count'] = count
        ref['DensitySum'] = np.bincount(pixel, rho, pixels)
        weight, norm = rho, count.astype(np.float64)
        estimate = np.divide(ref['DensitySum'], norm, out=np.zeros(pixels), where=count > 0)
    else:
        nx, ny, nz = grid.GetDimensions()
        origin, spacing = grid.GetOrigin(), grid.GetSpacing()
        # rho > 0 somewhere in a cell iff at one of its 8 corners (trilinear, rho >= 0).
        corner = vtk_to_numpy(grid.GetPointData().GetArray('Density')).reshape(nz, ny, nx) > 0
        positive = np.zeros((nz - 1, ny - 1, nx - 1), dtype=bool)
        for dz in (0, 1):
            for dy in (0, 1):
                for dx in (0, 1):
                    positive |= corner[dz:nz - 1 + dz, dy:ny - 1 + dy, dx:nx - 1 + dx]
        top = (nz - 2) - np.argmax(positive[::-1], axis=0)
        front = np.where(positive.any(axis=0), origin[2] + (top + 1) * spacing[2], -np.inf)

        def columns(centres, low, step, n):   # both columns for a centre on a cell face
            f = (centres - low) / step
            return (np.clip(np.ceil(f - 1.0 - 1e-9), 0, n - 1).astype(np.int64),
                    np.clip(np.floor(f + 1e-9), 0, n - 1).astype(np.int64))

        ci = columns(b[0] + (np.arange(w) + 0.5) * du, origin[0], spacing[0], nx - 1)
        cj = columns(b[2] + (np.arange(h) + 0.5) * dv, origin[1], spacing[1], ny - 1)
        zmax = np.max([front[jj[:, None], ii[None, :]] for ii in ci for jj in cj], axis=0)
        zmax = np.where(np.isfinite(zmax), zmax, np.nan).ravel()
        z = xyz[:, 2]
        edge = np.isnan(zmax) & (count > 0)
        at_edge = edge[pixel]
        nearest = np.full(pixels, -np.inf)
        np.maximum.at(nearest, pixel[at_edge], z[at_edge].astype(np.float64))
        zmax[edge] = nearest[edge]
        ref['ZMax'] = zmax
        weight = zmax[pixel]   # d = z_max - z, then w = a / (d^2 + a), in place
        weight -= z
        np.multiply(weight, weight, out=weight)
        weight += attenuation
        np.divide(attenuation, weight, out=weight)
        ref['WeightSum'] = norm = np.bincount(pixel, weight, pixels)
        weight *= rho
        ref['WeightedDensitySum'] = np.bincount(pixel, weight, pixels)
        estimate = np.divide(ref['WeightedDensitySum'], norm, out=np.zeros(pixels),
                             where=norm > 0)
    peak = estimate.max()
    ref['Estimate'] = estimate
    ref['Intensity'] = np.minimum(255.0, estimate * 255.0 / peak)
    colours = cloud.GetPointData().GetArray('Colors')
    if weight is not None and colours is not None:
        c = vtk_to_numpy(colours)
        value = np.zeros((pixels, 3))
        term = np.empty(len(rho))
        for k in range(3):   # sum weight x (c / 255), as the accumulator adds it
            np.divide(c[:, k], 255.0, out=term)
            term *= weight
            np.divide(np.bincount(pixel, term, pixels), norm, out=value[:, k], where=norm > 0)
        ref['RGB'] = np.floor(np.minimum(255.0, 255.0 * value / peak) + 0.5)
    return ref


def read_png(name):
    reader = vtkPNGReader()
    reader.SetFileName(name)
    reader.Update()
    data = reader.GetOutput()
    return vtk_to_numpy(data.GetPointData().GetScalars()).reshape(data.GetNumberOfPoints(), -1)


# Tolerances. The reference does the accumulator's floating-point operations on the same
# numbers, one point at a time in the points' order, so it agrees to the last bit
# (measured: 0). The bound allows any order of the sums: a sum of n positive terms is off
# by at most (n - 1) eps relative in any order, so two orders differ by < 2 n eps, the
# quotients by a few eps more: 4 (n + 1) eps of the largest value, n the most points in a
# pixel. The illuminant image as a sum instead of a mean is off by a factor Count >= 2
# wherever two points share a pixel. The grey PNG is floor(Intensity) (vtkImageCast
# truncates), the colour PNG the rainbow table's entry of it: a reference within 1e-9 of
# a level's edge may fall either side; the RGB PNG is the rounded colour reference.
cloud = sampler.GetClientSideObject().GetOutputDataObject(0)   # built-in session: no copy
grid = sampler.GetClientSideObject().GetOutputDataObject(1)
assert cloud.GetNumberOfPoints() == points, 'the sampler\'s output is not the whole cloud'
print()
start = time.perf_counter()
shape = None
for model, (stem, dims) in images.items():
    reader = vtkXMLImageDataReader()
    reader.SetFileName(stem + '.vti')
    reader.Update()
    image = reader.GetOutput()
    if dims[:2] != shape:   # one binning for the three images
        shape = dims[:2]
        pixel = pixel_of_points(cloud, shape)
    ref = reference_image(cloud, grid, model, shape, args.attenuation, pixel)
    fd = image.GetFieldData()
    assert fd.GetArray('NumberOfPoints').GetValue(0) == points and \
        fd.GetArray('OutsidePoints').GetValue(0) == 0, (model, 'points')
    assert [fd.GetArray(a).GetValue(k) for a in ('ViewRight', 'ViewUp') for k in range(3)] == \
        [1, 0, 0, 0, 1, 0], (model, 'not the default view')
    tolerance = 4.0 * (ref['count'].max() + 1) * np.finfo(np.float64).eps
    report = []
    for name, expected in ref.items():
        if name.islower():
            continue
        actual = vtk_to_numpy(image.GetPointData().GetArray(name)).astype(np.float64)
        actual = actual.reshape(expected.shape)
        known = ~np.isnan(expected)
        diff = np.abs(actual - expected)[known].max()
        scale = 1.0 if name in ('Count', 'RGB') else np.abs(expected[known]).max()
        report.append(f'{name} {diff / scale:.2g}')
        assert diff <= (0 if name in ('Count', 'RGB') else tolerance * scale), \
            f'{model}: {name} differs from the reference formed from the points: ' + \
            ', '.join(report)
    grey = read_png(stem + '.png')[:, 0].astype(np.float64)
    tie = np.abs(ref['Intensity'] - np.round(ref['Intensity'])) < 1e-9
    wrong = (grey != np.floor(ref['Intensity'])) & ~(tie & (np.abs(grey - ref['Intensity']) <= 1))
    colour = read_png(stem + '_colour.png')[:, :3].astype(np.int64)
    table = vtk_to_numpy(rainbow().MapScalars(numpy_to_vtk(ref['Intensity']), 0, -1))
    bins = ref['Intensity'] * 256 / 255   # the table's 256 entries over 0-255
    wrong_colour = ((colour != table[:, :3]).any(axis=1) &
                    ~(np.abs(bins - np.round(bins)) < 1e-9))
    wrong_rgb = 0
    if 'RGB' in ref:
        wrong_rgb = (read_png(stem + '_rgb.png')[:, :3] != ref['RGB']).any(axis=1).sum()
    print(f'check {model:<21} the .vti against the reference from the points (max relative '
          f'difference, bound {tolerance:.2g}): {", ".join(report)}; PNG pixels off it: '
          f'grey {wrong.sum()}, colour {wrong_colour.sum()}, rgb {wrong_rgb}')
    assert not wrong.any() and not wrong_colour.any() and wrong_rgb == 0, \
        f'{model}: a PNG differs from the reference'
print(f'checked        the three images and their PNGs against the points in '
      f'{time.perf_counter() - start:.2f} s')
