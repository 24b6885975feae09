"""Runs inside the ParaView application (paraview --script=...), driven by run_gui_test.sh.

The plugin is loaded as the GUI's plugin manager does; the filters are created through
the same server-manager controller the GUI's Apply uses and shown in the GUI's own render
view. What is drawn is checked against the numbers behind it: each screenshot is read
back pixel by pixel through the colour map in use and compared with the accumulator's
Intensity (or RGB) array, and the accumulator's arrays are compared with reference images
formed here, with numpy, from the sampled points themselves (binning, the models'
formulas, z_max from the grid's columns); the point cloud's screenshot is compared with
the points' projections. Writes RESULT (the last line says 'passed') into the output
folder; any failure is written there too. The multiblock case follows it in the same
application, played through the widgets (multiblock.xml, test_gui_multiblock.py).
"""
import os
import sys
import time
import traceback

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

PLUGIN = os.environ['METROPOLIS_PLUGIN']
MACROS = os.environ['METROPOLIS_MACROS']
OUTPUT = os.environ['METROPOLIS_GUI_OUTPUT']
os.makedirs(OUTPUT, exist_ok=True)
log = open(os.path.join(OUTPUT, 'RESULT'), 'w')


def say(text):
    log.write(text + '\n')
    log.flush()
    print(text, flush=True)


def check(condition, text):
    if not condition:
        raise AssertionError(text)
    say('ok   ' + text)


# What is drawn against the numbers. The screenshot helpers follow test_gui_multiblock.py
# (the Slice representation's texel mapping, the colour map's colours of each texel); the
# reference images are formed here, with numpy, from the sampled points themselves.
EPS = np.finfo(np.float64).eps
SPENT = {}


def timed(f):
    """Adds f's seconds to SPENT (the checks' cost, reported at the end)."""
    def wrapper(*args, **kwargs):
        start = time.perf_counter()
        try:
            return f(*args, **kwargs)
        finally:
            SPENT[f.__name__] = SPENT.get(f.__name__, 0.0) + time.perf_counter() - start
    return wrapper


def field(data, name):
    a = data.GetFieldData().GetArray(name)
    if a is None:
        raise AssertionError(f'no field array {name}')
    return vtk_to_numpy(a).astype(np.float64).ravel()


def point_array(data, name):
    a = data.GetPointData().GetArray(name)
    if a is None:
        raise AssertionError(f'no point array {name}')
    return vtk_to_numpy(a)


def cell_array(data, name):
    a = data.GetCellData().GetArray(name)
    if a is None:
        raise AssertionError(f'no cell array {name}')
    return vtk_to_numpy(a)


def read_rgb(path):
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    png = reader.GetOutput()
    w, h, _ = png.GetDimensions()
    rgb = vtk_to_numpy(png.GetPointData().GetScalars()).reshape(h, w, -1)[:, :, :3]
    return rgb.astype(np.int64)   # rows bottom-up, as the view's y


def mapped(lut, values):
    """RGB of values through the colour map, as the image mapper colours its texels."""
    array = numpy_to_vtk(np.ascontiguousarray(values, dtype=np.float64).ravel(), deep=1)
    colours = lut.MapScalars(array, 0, -1)   # VTK_COLOR_MODE_DEFAULT, all components
    return vtk_to_numpy(colours)[:, :3].astype(np.int64).reshape(np.shape(values) + (3,))


@timed
def screenshot(view, name):
    """The view saved at its own size (another size is rendered larger and resampled,
    which blends pixels), FXAA off (it blends the pixels along texel edges)."""
    view.UseFXAA = 0
    Render(view)
    png = os.path.join(OUTPUT, name)
    SaveScreenshot(png, view, ImageResolution=list(view.ViewSize))
    rgb = read_rgb(png)
    check(list(rgb.shape[1::-1]) == list(view.ViewSize), f'{name}: saved at the view size')
    return rgb


def pixel_positions(view, shape):
    """World x, y of each screenshot pixel's centre and the pixel's size: the view looks
    down -z with a parallel projection, 2 x the camera's parallel scale world units high."""
    h, w = shape
    camera = view.GetActiveCamera()
    size = 2.0 * camera.GetParallelScale() / h
    fx, fy, _ = camera.GetFocalPoint()
    x = fx + (np.arange(w) + 0.5 - w / 2.0) * size
    y = fy + (np.arange(h) + 0.5 - h / 2.0) * size
    xx, yy = np.meshgrid(x, y)
    return xx, yy, size


def drawn_texels(image, xx, yy):
    """The texel (i + W j) the Slice representation draws at world (x, y), where it draws
    the image, and where (x, y) is within 2% of a texel of a texel edge (a tie the
    rasteriser may break either way): W x H texels over origin to origin + (W - 1) du."""
    (ox, oy, _), (du, dv, _) = image.GetOrigin(), image.GetSpacing()
    w, h, _ = image.GetDimensions()
    s = (xx - ox) / ((w - 1) * du) * w
    t = (yy - oy) / ((h - 1) * dv) * h
    on = (s >= 0) & (s < w) & (t >= 0) & (t < h)
    tie = (np.abs(s - np.round(s)) < 0.02) | (np.abs(t - np.round(t)) < 0.02)
    i = np.where(on, np.floor(s), 0).astype(np.int64)
    j = np.where(on, np.floor(t), 0).astype(np.int64)
    return i + w * j, on, tie


def grey_levels(lut, top):
    """For each grey level of the colour map, the mean of the values in [0, top] it paints
    that grey (NaN for a level it never paints), and the widest level's width."""
    values = np.linspace(0.0, top, 4097)
    grey = mapped(lut, values)[:, 0]
    level = np.full(256, np.nan)
    width = 0.0
    for g in np.unique(grey):
        painted = values[grey == g]
        level[g] = painted.mean()
        width = max(width, painted.max() - painted.min() + values[1])
    return level, width


def correlation(a, b):
    a = a - a.mean()
    b = b - b.mean()
    return float((a * b).sum() / np.sqrt((a * a).sum() * (b * b).sum()))


@timed
def check_drawn(name, rgb, view, shown, lut):
    """The screenshot against the numbers, pixel by pixel where each image is drawn.

    shown: (label, image, x offset of its display, reference Intensity from the points).
    Each pixel off the texel edges has the colour map's colour of the Intensity of the
    texel drawn there, to 1 level (multiblock case); the view is black elsewhere. Then the
    grey levels, mapped back to Intensity through the colour map (each level: the mean of
    the Intensities painted that grey), correlate with the Intensity array and with the
    reference formed from the points. The only noise between them is the colour map's
    quantisation: a pixel within 1 level of its texel's colour maps back to within
    e = 1.5 level widths of its Intensity, so for the n compared pixels the centred
    vectors differ by at most e sqrt(n), while the Intensities' centred vector has length
    sigma sqrt(n) (sigma their standard deviation): the angle between them has
    sin <= e / sigma, i.e. r >= sqrt(1 - (e / sigma)^2). The reference equals Intensity
    to 1e-12 (checked before), which is nothing beside e."""
    xx, yy, _ = pixel_positions(view, rgb.shape[:2])
    level, width = grey_levels(lut, 255.0) if lut is not None else (None, 0.0)
    drawn_anywhere = np.zeros(rgb.shape[:2], bool)
    for label, image, offset, reference in shown:
        texel, on, tie = drawn_texels(image, xx - offset, yy)
        drawn_anywhere |= on
        compared = on & ~tie
        intensity = point_array(image, 'Intensity').astype(np.float64)
        if lut is None:   # the RGB image, shown as it is
            expected = point_array(image, 'RGB').astype(np.int64)[texel[compared]]
        else:
            expected = mapped(lut, intensity[texel[compared]])
        agree = np.abs(rgb[compared] - expected).max(axis=1) <= 1
        say(f'{name}, {label}: {on.sum()} pixels on the image, {agree.sum()} of the '
            f'{compared.sum()} off texel edges the colour of their texel')
        check(compared.sum() > 1000 and agree.all(),
              f'{name}, {label}: each pixel has the colour of its texel\'s Intensity (1 level)')
        if reference is None:
            continue
        back = level[rgb[:, :, 0][compared]]
        values = intensity[texel[compared]]
        sigma = values.std()
        bound = np.sqrt(max(0.0, 1.0 - (1.5 * width / sigma) ** 2))
        r_array = correlation(back, values)
        r_reference = correlation(back, reference[texel[compared]])
        say(f'{name}, {label}: grey levels mapped back vs Intensity r = {r_array:.6f}, vs '
            f'the reference from the points r = {r_reference:.6f} (bound {bound:.6f}, '
            f'level width {width:.3f}, sigma {sigma:.2f})')
        check(not np.isnan(back).any() and r_array >= bound and r_reference >= bound,
              f'{name}, {label}: the drawn grey levels correlate with Intensity and with '
              f'the reference from the points to the quantisation bound')
    check(not rgb[~drawn_anywhere].any(), f'{name}: around the images the view is black')


def dilated(mask, reach):
    """mask grown by a disc of reach pixels."""
    h, w = mask.shape
    grown = np.zeros((h + 2 * reach, w + 2 * reach), bool)
    for di in range(-reach, reach + 1):
        for dj in range(-reach, reach + 1):
            if di * di + dj * dj <= reach * reach:
                grown[reach + di:reach + di + h, reach + dj:reach + dj + w] |= mask
    return grown[reach:reach + h, reach:reach + w]


@timed
def check_cloud_drawn(rgb, view, cloud, display):
    """The Point Gaussian cloud against the points: the view looks down -z with a parallel
    projection, so point (x, y, z) is drawn as a shaded sphere of GaussianRadius (world
    units) centred on the screenshot pixel over (x, y). What is drawn (any non-black
    pixel) lies within that radius, plus a pixel, of a pixel holding a point; and every
    pixel holding a point has something drawn within one pixel (its own splat, or a nearer
    one over it; a sphere's rim is shaded black, so the pixel itself may be)."""
    h, w = rgb.shape[:2]
    xx, yy, size = pixel_positions(view, (h, w))
    xyz = vtk_to_numpy(cloud.GetPoints().GetData()).astype(np.float64)
    col = np.floor((xyz[:, 0] - (xx[0, 0] - 0.5 * size)) / size).astype(np.int64)
    row = np.floor((xyz[:, 1] - (yy[0, 0] - 0.5 * size)) / size).astype(np.int64)
    check(((col >= 0) & (col < w) & (row >= 0) & (row < h)).all(),
          'cloud: every point projects into the screenshot')
    occupied = np.zeros((h, w), bool)
    occupied[row, col] = True
    drawn = rgb.max(axis=2) > 0
    reach = int(np.ceil(display.GaussianRadius / size)) + 1
    near = dilated(occupied, reach)
    covered = dilated(drawn, 1)
    say(f'cloud: {occupied.sum()} pixels hold points, {drawn[occupied].mean():.4f} of them '
        f'drawn, {covered[occupied].mean():.4f} within a pixel of a drawn one; {drawn.sum()} '
        f'drawn pixels, {(drawn & ~near).sum()} farther than {reach} pixels from a point '
        f'(GaussianRadius {display.GaussianRadius:.3g}, pixel {size:.3g})')
    check(not (drawn & ~near).any(), 'cloud: nothing is drawn farther than a splat from a point')
    check(covered[occupied].all(), 'cloud: every point is drawn (within a pixel)')


def plane_of(cloud, shape):
    """The default view's image plane (Docs/Accumulator.md, The pixel mapping): right, up
    and depth are world x, y and z; it covers the sampler's SourceBounds; pixel (i, j)
    holds U0 + i du <= u < U0 + (i + 1) du (the far edge to the last pixel)."""
    w, h = shape
    b = field(cloud, 'SourceBounds')
    return b, (b[1] - b[0]) / w, (b[3] - b[2]) / h


def support_front(grid, b, du, dv, shape):
    """z_max from the grid (Docs/Accumulator.md, z_max: the largest depth of the support on
    the line through the pixel's centre): the top face of the highest cell where rho > 0
    (one of its 8 corners' point Density is), in the cell column under the centre, the
    larger of two columns for a centre on a cell face (within 1e-9 of a cell); NaN where
    there is none."""
    w, h = shape
    nx, ny, nz = grid.GetDimensions()
    origin, spacing = grid.GetOrigin(), grid.GetSpacing()
    corner = (point_array(grid, 'Density') > 0).reshape(nz, ny, nx)
    positive = np.zeros((nz - 1, ny - 1, nx - 1), dtype=bool)
    for dz in (0, 1):
        for dy in (0, 1):
            for dx in (0, 1):
                positive |= corner[dz:nz - 1 + dz, dy:ny - 1 + dy, dx:nx - 1 + dx]
    top = (nz - 2) - np.argmax(positive[::-1], axis=0)
    front = np.where(positive.any(axis=0), origin[2] + (top + 1) * spacing[2], -np.inf)

    def columns(centres, low, step, n):
        f = (centres - low) / step
        return (np.clip(np.ceil(f - 1.0 - 1e-9), 0, n - 1).astype(np.int64),
                np.clip(np.floor(f + 1e-9), 0, n - 1).astype(np.int64))

    i = columns(b[0] + (np.arange(w) + 0.5) * du, origin[0], spacing[0], nx - 1)
    j = columns(b[2] + (np.arange(h) + 0.5) * dv, origin[1], spacing[1], ny - 1)
    zmax = np.max([front[jj[:, None], ii[None, :]] for ii in i for jj in j], axis=0)
    return np.where(np.isfinite(zmax), zmax, np.nan).ravel()


BINNED = {}


def binned(cloud, shape):
    """Each point's pixel (i + W j) and the points per pixel, by the pixel mapping of
    plane_of; kept for the cloud's other images (10M points: in-place steps, since each
    fresh 80 MB temporary costs about 0.1 s of page faults here)."""
    key = (cloud.GetAddressAsString('vtkPolyData'), cloud.GetMTime(), tuple(shape))
    if key not in BINNED:
        w, h = shape
        b, du, dv = plane_of(cloud, shape)
        xyz = vtk_to_numpy(cloud.GetPoints().GetData())
        pixel = np.zeros(len(xyz), np.int64)
        f = np.empty(len(xyz), np.float64)
        for axis, low, step, size, scale in ((1, b[2], dv, h, w), (0, b[0], du, w, 1)):
            f[:] = xyz[:, axis]
            f -= low
            f /= step
            np.floor(f, out=f)
            np.clip(f, 0, size - 1, out=f)
            pixel += f.astype(np.int64) * scale
        BINNED.clear()
        BINNED[key] = pixel, np.bincount(pixel, minlength=w * h)
    return BINNED[key]


@timed
def reference_image(cloud, grid, model, shape, attenuation=50.0, top=255.0, colours=True):
    """The accumulator's arrays formed here from the points, by the models' formulas
    (Docs/Accumulator.md): Count and DensitySum binned with numpy; X-ray Estimate =
    Count / N x TotalMass / (du dv); illuminant DensitySum / Count (the per-pixel mean);
    attenuated sum w rho / sum w with w = a / ((z_max - z)^2 + a), z_max from the grid's
    columns (else, at an edge pixel, the largest depth of its points); Intensity =
    Estimate x I_max / max Estimate; colours sum rho c (attenuated w rho c) / Count (sum w)
    x 255 / max Estimate, rounded (if colours and the points have Colors). Empty pixels 0."""
    w, h = shape
    pixels = w * h
    b, du, dv = plane_of(cloud, shape)
    pixel, count = binned(cloud, shape)
    rho = point_array(cloud, 'Density').astype(np.float64, copy=False)
    # Upper case: the accumulator's array of that name; 'count' the points per pixel.
    ref = {'count': count}
    if model != 'AttenuatedIlluminant':
        ref['Count'] = count
    if model == 'XRay':
        estimate = count / rho.size * field(cloud, 'TotalMass')[0] / (du * dv)
        weight, norm = None, None
    elif model == 'Illuminant':
        weight, norm = rho, count.astype(np.float64)
        ref['DensitySum'] = np.bincount(pixel, rho, pixels)
        estimate = np.divide(ref['DensitySum'], norm, out=np.zeros(pixels), where=count > 0)
    else:
        z = vtk_to_numpy(cloud.GetPoints().GetData())[:, 2]
        zmax = support_front(grid, b, du, dv, shape)
        edge = np.isnan(zmax) & (count > 0)
        at_edge = edge[pixel]
        nearest = np.full(pixels, -np.inf)
        np.maximum.at(nearest, pixel[at_edge], z[at_edge].astype(np.float64))
        zmax[edge] = nearest[edge]
        ref['ZMax'] = zmax
        wa = zmax[pixel]   # then d = z_max - z, d^2 + a, w, in place
        wa -= z
        np.multiply(wa, wa, out=wa)
        wa += attenuation
        np.divide(attenuation, wa, out=wa)
        ref['WeightSum'] = norm = np.bincount(pixel, wa, pixels)
        weight = wa
        weight *= rho
        ref['WeightedDensitySum'] = np.bincount(pixel, weight, pixels)
        estimate = np.divide(ref['WeightedDensitySum'], norm, out=np.zeros(pixels),
                             where=norm > 0)
    peak = estimate.max()
    ref['Estimate'] = estimate
    ref['Intensity'] = np.minimum(top, estimate * top / peak)
    colours = cloud.GetPointData().GetArray('Colors') if colours else None
    if weight is not None and colours is not None:
        c = vtk_to_numpy(colours)[:, :3].astype(np.float64)
        value = np.stack([np.divide(np.bincount(pixel, weight * (c[:, k] / 255.0), pixels),
                                    norm, out=np.zeros(pixels), where=norm > 0)
                          for k in range(3)], axis=1)
        ref['RGB'] = np.floor(np.minimum(255.0, 255.0 * value / peak) + 0.5)
    return ref


@timed
def check_numbers(label, image, cloud, ref, points):
    """The accumulator's arrays against the reference from the same points. The reference
    does the accumulator's floating-point operations on the same numbers, one point at a
    time in the points' order, so it agrees to the last bit (measured: 0); the bound
    allows any order of the sums: a sum of n positive terms is off by at most (n - 1) eps
    relative in any order, so two orders differ by < 2 n eps, and the quotients by a few
    eps more: 4 (n + 1) eps relative to the largest value, n the most points in a pixel.
    The illuminant image as a sum (no mean) is off by a factor Count >= 2 wherever two
    points share a pixel."""
    check(cloud.GetNumberOfPoints() == points and field(image, 'NumberOfPoints')[0] == points
          and field(image, 'OutsidePoints')[0] == 0,
          f'{label}: the image is formed from the {points} points of the cloud, none outside')
    check(field(image, 'ViewRight').tolist() == [1.0, 0.0, 0.0] and
          field(image, 'ViewUp').tolist() == [0.0, 1.0, 0.0],
          f'{label}: the image plane is world x, y (default view)')
    w, h, _ = image.GetDimensions()
    b, du, dv = plane_of(cloud, (w, h))
    check(np.allclose(image.GetOrigin()[:2], (b[0] + 0.5 * du, b[2] + 0.5 * dv), rtol=0,
                      atol=1e-12 * (b[1] - b[0])) and
          np.allclose(image.GetSpacing()[:2], (du, dv), rtol=1e-12, atol=0),
          f'{label}: the pixels are SourceBounds cut into {w} x {h}')
    tolerance = 4.0 * (ref['count'].max() + 1) * EPS
    report, bad = [], []
    for name, expected in ref.items():
        if name.islower():
            continue
        actual = point_array(image, name).astype(np.float64).reshape(expected.shape)
        known = ~np.isnan(expected)   # ZMax: NaN where the reference has no z_max
        diff = np.abs(actual - expected)[known].max()
        if name in ('Count', 'RGB'):   # whole numbers: exact
            report.append(f'{name} max |diff| {diff:.0f}')
            good = diff == 0
        else:
            diff /= np.abs(expected[known]).max()
            report.append(f'{name} {diff:.3g}')
            good = diff <= tolerance
        bad += [] if good else [name]
    say(f'{label}: max relative differences from the reference (bound {tolerance:.2g}): '
        + ', '.join(report))
    check(not bad, f'{label}: ' + ', '.join(ref_names(ref)) + ' are the reference formed from '
          'the points' + (f' (not {", ".join(bad)})' if bad else ''))


def ref_names(ref):
    return [name for name in ref if not name.islower()]


def run_macro(name):
    path = os.path.join(MACROS, name)
    with open(path) as f:
        code = compile(f.read(), path, 'exec')
    exec(code, {'__name__': '__main__'})


SAMPLER_GROUPS = {
    'Density': ['Scalars', 'FollowColorMapOpacity', 'TransferFunction', 'ColorTransferFunction',
                'TransferFunctionMode', 'ScalarOpacityUnitDistance', 'MaximumOpacity',
                'Classification', 'ScalarComponent'],
    'Sampling': ['NumberOfPoints', 'Seed', 'SamplingMethod', 'ProposalRules', 'StepLength',
                 'JumpInterval', 'BurnIn', 'NumberOfChains'],
    'Output': ['OutputPointsPrecision', 'GenerateVertices', 'GenerateNormals'],
    'Performance': ['NumberOfThreads', 'UseImageFastPath', 'UseTetrahedralFastPath',
                    'BlockDrawMinimumVertices'],
}
ACCUMULATOR_GROUPS = {
    'Model': ['RenderingModel', 'AttenuationA', 'UseColors', 'Shade', 'Ambient', 'Diffuse',
              'Specular', 'SpecularPower', 'UseSamplerDensityField'],
    'Image': ['ViewDirection', 'ViewUp', 'ViewCenter', 'ViewHeight', 'Resolution',
              'MaximumIntensity'],
    'Performance and Streaming': ['NumberOfPasses', 'NumberOfThreads', 'UseImageFastPath'],
}


def groups_of(proxy):
    groups = {}
    for i in range(proxy.GetNumberOfPropertyGroups()):
        group = proxy.GetPropertyGroup(i)
        groups[group.GetXMLLabel()] = [group.GetPropertyName(k)
                                       for k in range(group.GetNumberOfProperties())]
    return groups


def check_panel(pxm):
    """What the Properties panel is built from: the panel makes widgets for int, double,
    string and proxy properties only (an IdTypeVectorProperty gets none), in the groups."""
    sampler = pxm.GetPrototypeProxy('filters', 'MetropolisPointSampler')
    for name in ('NumberOfPoints', 'BurnIn'):
        check(sampler.GetProperty(name).IsA('vtkSMIntVectorProperty'),
              f'{name} is an int property (the panel shows a widget for it)')
    check(sampler.GetProperty('NumberOfPoints').GetDefaultValue(0) == 1000000,
          'NumberOfPoints defaults to 1000000')
    check(groups_of(sampler) == SAMPLER_GROUPS, 'the sampler\'s property groups')
    accumulator = pxm.GetPrototypeProxy('filters', 'ParticleImageAccumulator')
    check(groups_of(accumulator) == ACCUMULATOR_GROUPS, 'the accumulator\'s property groups')
    # The diagnostic is the last property and never shown.
    iterator = sm.vtkSMOrderedPropertyIterator()
    iterator.SetProxy(sampler)
    names = []
    iterator.Begin()
    while not iterator.IsAtEnd():
        names.append(iterator.GetKey())
        iterator.Next()
    check(names[-1] == 'NumberOfSetUps' and
          sampler.GetProperty('NumberOfSetUps').GetPanelVisibility() == 'never',
          'NumberOfSetUps comes last and is hidden')
    # Composite inputs are in the input domains (the filters menu offers the filters).
    for proxy, port, types in ((sampler, 'Input', ['vtkDataSet', 'vtkCompositeDataSet']),
                               (accumulator, 'Input', ['vtkPointSet', 'vtkCompositeDataSet']),
                               (accumulator, 'Source', ['vtkDataSet', 'vtkCompositeDataSet'])):
        domain = proxy.GetProperty(port).FindDomain('vtkSMDataTypeDomain')
        text = domain.GetDomainDescription()
        check(all(t in text for t in types),
              f'{proxy.GetXMLName()}.{port} accepts {" and ".join(types)}')
    # Every property a user may set, on every proxy of the plugin, is of a kind the panel
    # makes a widget for (int, double, string, proxy and input properties; an
    # IdTypeVectorProperty gets none), or names its own panel widget.
    widgets = ('vtkSMIntVectorProperty', 'vtkSMDoubleVectorProperty',
               'vtkSMStringVectorProperty', 'vtkSMProxyProperty')
    settable = 0
    for group, name in (('sources', 'TornadoSource'), ('filters', 'MetropolisPointSampler'),
                        ('filters', 'ParticleImageAccumulator'),
                        ('representations', 'MetropolisImageRepresentation')):
        proxy = pxm.GetPrototypeProxy(group, name)
        iterator = sm.vtkSMPropertyIterator()
        iterator.SetProxy(proxy)
        iterator.Begin()
        while not iterator.IsAtEnd():
            prop = iterator.GetProperty()
            if not prop.GetInformationOnly() and prop.GetPanelVisibility() != 'never':
                settable += 1
                check(any(prop.IsA(kind) for kind in widgets) or prop.GetPanelWidget(),
                      f'{name}.{iterator.GetKey()} has a widget in the Properties panel')
            iterator.Next()
    say(f'{settable} settable properties, each with a widget')


def check_composite_domain(tornado):
    """A multiblock of the tornado is a valid sampler input in the GUI's sense."""
    group = GroupDatasets(Input=[tornado])
    group.UpdatePipeline()
    pxm = sm.vtkSMProxyManager.GetProxyManager().GetActiveSessionProxyManager()
    sampler = pxm.GetPrototypeProxy('filters', 'MetropolisPointSampler')
    domain = sampler.GetProperty('Input').FindDomain('vtkSMDataTypeDomain')
    check(group.GetDataInformation().DataInformation.GetCompositeDataClassName() is not None
          and domain.IsInDomain(group.SMProxy, 0) == 1,
          'a multiblock data set is in the sampler\'s input domain')
    Delete(group)


def run():
    LoadPlugin(PLUGIN, remote=False, ns=globals())
    import metropolis_sampling
    pxm = sm.vtkSMProxyManager.GetProxyManager().GetActiveSessionProxyManager()
    for group, name in (('filters', 'MetropolisPointSampler'),
                        ('filters', 'ParticleImageAccumulator'), ('sources', 'TornadoSource')):
        prototype = pxm.GetPrototypeProxy(group, name)
        hints = prototype.GetHints()
        menu = hints.FindNestedElementByName('ShowInMenu') if hints else None
        check(menu is not None and menu.GetAttribute('category') == 'Metropolis Sampling',
              f'{name} is in the Metropolis Sampling menu category')
        check(prototype.GetDocumentation().GetShortHelp() is not None, f'{name} has short help')
    check_panel(pxm)

    view = GetActiveViewOrCreate('RenderView')
    view.ViewSize = [600, 500]
    view.UseColorPaletteForBackground = 0
    view.Background = [0, 0, 0]
    view.OrientationAxesVisibility = 0

    tornado = TornadoSource(Dimensions=[64, 64, 64])
    check_composite_domain(tornado)
    funnel = GetOpacityTransferFunction('VelocityMagnitude')
    funnel.Points = [0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0]
    sampler = MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                     TransferFunction=funnel, NumberOfPoints=300000)
    display = Show(sampler, view)
    Hide(tornado, view)
    check(display.Representation == 'Metropolis Image',
          'the points show as Metropolis Image by default')
    display.SetRepresentationType('Point Gaussian')
    check(display.Representation == 'Point Gaussian', 'the cloud shows as Point Gaussian')
    check(list(display.ColorArrayName) == ['POINTS', 'Density'], 'coloured by Density')
    outline = GetDisplayProperties(OutputPort(sampler, 1), view)
    check(outline.Representation == 'Outline', 'the density field shows as an outline')
    view.CameraPosition = [31.5, 31.5, 200.0]
    view.CameraFocalPoint = [31.5, 31.5, 31.5]
    view.CameraViewUp = [0, 1, 0]
    view.CameraParallelProjection = 1
    ResetCamera(view)
    Render(view)
    Hide(OutputPort(sampler, 1), view)
    check_cloud_drawn(screenshot(view, 'gui_cloud.png'), view, sm.Fetch(sampler), display)

    # Editing the opacity function (what the Color Map Editor does) changes the points.
    mass = sampler.FieldData['TotalMass'].GetRange()[0]
    funnel.Points = [0.0, 0.0, 0.5, 0.0, 0.27, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0]
    Render(view)
    check(sampler.FieldData['TotalMass'].GetRange()[0] < mass,
          'editing the opacity function re-samples')
    funnel.Points = [0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0]

    # The three images, shown in the render view like the paper's figures, against the
    # numbers: the screenshot against the Intensity array, the arrays against the
    # reference formed from the points.
    Hide(sampler, view)
    Hide(OutputPort(sampler, 1), view)
    cloud = sm.Fetch(sampler)
    grid = sm.Fetch(sampler, idx=1)
    # The colour map of every Intensity display (show_image sets its preset and range).
    intensity_map = GetColorTransferFunction('Intensity').GetClientSideObject()
    for model in metropolis_sampling.MODELS:
        accumulator = ParticleImageAccumulator(Input=OutputPort(sampler, 0),
                                               Source=OutputPort(sampler, 1),
                                               RenderingModel=model, AttenuationA=50)
        shown = metropolis_sampling.show_image(accumulator, view)
        check(shown.Representation == 'Slice', f'{model}: the image shows as a slice')
        check(view.InteractionMode == '2D', f'{model}: the view is 2-D')
        info = accumulator.GetDataInformation()
        check(info.GetExtent() == (0, 63, 0, 63, 0, 0), f'{model}: 64 x 64 from the grid')
        image = sm.Fetch(accumulator)
        ref = reference_image(cloud, grid, model, (64, 64))
        rgb = screenshot(view, f'gui_{model.lower()}.png')
        check_drawn(model, rgb, view, [(model, image, 0.0, ref['Intensity'])], intensity_map)
        check_numbers(model, image, cloud, ref, 300000)
        Hide(accumulator, view)
    # Colour: the array's colour map colours the particles; the attenuated model's RGB
    # image shows in the view as it is.
    lut = GetColorTransferFunction('VelocityMagnitude')
    lut.ApplyPreset('Jet', True)
    lut.RescaleTransferFunction(0.2, 0.32)
    sampler.ColorTransferFunction = lut
    coloured = ParticleImageAccumulator(Input=OutputPort(sampler, 0), Source=OutputPort(sampler, 1),
                                        RenderingModel='AttenuatedIlluminant', AttenuationA=50)
    shown = metropolis_sampling.show_image(coloured, view, rgb=True)
    check(list(shown.ColorArrayName) == ['POINTS', 'RGB'] and shown.MapScalars == 0,
          'the colour image shows its RGB as it is')
    image = sm.Fetch(coloured)
    cloud = sm.Fetch(sampler)
    ref = reference_image(cloud, grid, 'AttenuatedIlluminant', (64, 64))
    check('RGB' in ref, 'the points carry the colour map\'s Colors')
    check_numbers('AttenuatedIlluminant, colour', image, cloud, ref, 300000)
    rgb = screenshot(view, 'gui_attenuatedilluminant_rgb.png')
    check_drawn('AttenuatedIlluminant, colour', rgb, view,
                [('RGB', image, 0.0, None)], None)
    texels = ref['RGB'][ref['count'] > 0]
    check(((texels.max(axis=1) - texels.min(axis=1)) > 40).mean() > 0.05,
          'the colour image is in colour (channels 40 apart on > 5% of its pixels)')
    Hide(coloured, view)
    # Streaming in the application: the image formed in 4 passes (the pipeline executes
    # the sampler once per pass) is shown like the others and is the one-pass image.
    whole = ParticleImageAccumulator(Input=OutputPort(sampler, 0), Source=OutputPort(sampler, 1),
                                     RenderingModel='Illuminant')
    streamed = ParticleImageAccumulator(Input=OutputPort(sampler, 0),
                                        Source=OutputPort(sampler, 1),
                                        RenderingModel='Illuminant', NumberOfPasses=4)
    metropolis_sampling.show_image(streamed, view)
    image = sm.Fetch(streamed)
    counts = [sm.Fetch(whole).GetPointData().GetArray('Count'),
              image.GetPointData().GetArray('Count')]
    check(counts[0].GetNumberOfTuples() == 64 * 64 and
          all(counts[0].GetValue(i) == counts[1].GetValue(i) for i in range(64 * 64)),
          'streamed in 4 passes: the counts of the one-pass image')
    # The passes add each pixel's points in another order than one pass: equal to the
    # reference within the any-order bound of check_numbers.
    cloud = sm.Fetch(sampler)
    ref = reference_image(cloud, grid, 'Illuminant', (64, 64), colours=False)
    rgb = screenshot(view, 'gui_streamed.png')
    check_drawn('streamed', rgb, view, [('Illuminant', image, 0.0, ref['Intensity'])],
                intensity_map)
    check_numbers('streamed', image, cloud, ref, 300000)
    Hide(streamed, view)
    Delete(streamed)
    Delete(whole)
    view.InteractionMode = '3D'
    view.CameraParallelProjection = 0
    Show(sampler, view)

    # The macro links the sampler to the array's opacity function and colour map, the
    # ones the Color Map Editor edits.
    SetActiveSource(sampler)
    run_macro('Metropolis_Use_Array_Color_Map.py')
    check(sampler.TransferFunction.SMProxy == GetOpacityTransferFunction('VelocityMagnitude').SMProxy,
          'macro: the sampler uses the array\'s opacity function')
    check(sampler.ColorTransferFunction.SMProxy == GetColorTransferFunction('VelocityMagnitude').SMProxy,
          'macro: the sampler uses the array\'s colour map')

    # Render what the user looks at: an oblique camera drives the accumulator.
    SetActiveView(view)
    view.CameraPosition = [150.0, -80.0, 120.0]
    view.CameraFocalPoint = [31.5, 31.5, 31.5]
    view.CameraViewUp = [0, 0, 1]
    Render(view)
    sampler.UpdatePipeline()
    sampler_runs = [0]
    observer = sampler.GetClientSideObject().AddObserver(
        'StartEvent', lambda *a: sampler_runs.__setitem__(0, sampler_runs[0] + 1))
    follow = ParticleImageAccumulator(Input=OutputPort(sampler, 0), Source=OutputPort(sampler, 1),
                                      RenderingModel='AttenuatedIlluminant')
    direction, up, size = metropolis_sampling.image_from_camera(follow, view)
    follow.UpdatePipeline()
    extent = follow.GetDataInformation().GetExtent()
    check(extent[1] + 1 == size[0] and extent[3] + 1 == size[1],
          f'image_from_camera: the image is the view size {size}')
    d = follow.FieldData['ViewDirection']
    check(all(abs(d.GetRange(k)[0] - direction[k]) < 1e-9 for k in range(3)),
          'image_from_camera: the accumulator looks along the camera')
    SetActiveSource(sampler)
    SetActiveView(view)
    run_macro('Metropolis_Image_From_Camera.py')
    made = GetActiveSource()
    check(made.GetXMLName() == 'ParticleImageAccumulator' and
          list(made.Resolution) == list(view.ViewSize), 'macro: an image of what the view shows')
    made.UpdatePipeline()
    check(sampler_runs[0] == 0, 'the accumulators and the macro ran the sampler %d times: none'
          % sampler_runs[0])
    sampler.GetClientSideObject().RemoveObserver(observer)
    # The panel's tooltip for Resolution says what 0 means.
    resolution_help = made.GetProperty('Resolution').GetDocumentation().GetDescription()
    check('0 chooses' in resolution_help, 'Resolution explains 0 0: ' + resolution_help[:60])

    # The paper's three pictures of the default scene: the macro with nothing selected.
    SetActiveSource(None)
    run_macro('Metropolis_Paper_Figures.py')
    figures = {metropolis_sampling.MODELS[p.SMProxy.GetProperty('RenderingModel').GetElement(0)]: p
               for p in GetSources().values()
               if p.GetXMLName() == 'ParticleImageAccumulator'
               and p.Input.GetDataInformation().GetNumberOfPoints() == 10000000}
    check(len(figures) == 3, 'macro: three accumulators on the 10M points')
    # The screenshots at the view's own size (1200 x 400, the framing's aspect).
    view.ViewSize = [1200, 400]
    displays = metropolis_sampling.show_figures(figures, view, aspect=3.0)
    images = {model: sm.Fetch(figures[model]) for model in metropolis_sampling.MODELS}
    shown = [(model, images[model], d.Position[0], None)
             for model, d in zip(metropolis_sampling.MODELS, displays)]
    rgb = screenshot(view, 'gui_paper_figures_jet.png')
    check_drawn('paper figures (Jet)', rgb, view, shown, intensity_map)
    # The grey picture, read back through the grey map, against the reference from the
    # 10M points (the client's objects: the GUI is a built-in session, no copy).
    GetColorTransferFunction('Intensity').ApplyPreset('Grayscale', True)
    sampler10m = [p for p in GetSources().values() if p.GetXMLName() == 'MetropolisPointSampler'
                  and p.NumberOfPoints == 10000000]
    check(len(sampler10m) == 1, 'macro: the default scene is sampled with 10M points')
    cloud = sampler10m[0].GetClientSideObject().GetOutputDataObject(0)
    grid = sampler10m[0].GetClientSideObject().GetOutputDataObject(1)
    shown = []
    for model, d in zip(metropolis_sampling.MODELS, displays):
        w, h, _ = images[model].GetDimensions()
        check((w, h) == (256, 256), f'paper figures, {model}: 256 x 256 from the grid')
        ref = reference_image(cloud, grid, model, (w, h), colours=False)
        shown.append((model, images[model], d.Position[0], ref['Intensity'], ref))
    rgb = screenshot(view, 'gui_paper_figures.png')
    check_drawn('paper figures', rgb, view, [s[:4] for s in shown], intensity_map)
    for model, image, _, _, ref in shown:
        check_numbers(f'paper figures, {model}', image, cloud, ref, 10000000)
    say('seconds spent: ' + ', '.join(f'{k} {v:.1f}' for k, v in SPENT.items()))
    say('passed')


try:
    run()
except Exception:
    say('FAILED\n' + traceback.format_exc())
log.close()
