"""The multiblock case of the GUI test: run by the GUI's Python shell (Run Script, played by
multiblock.xml) after the File > Open dialog opened two_wavelets.vtm (written by
write_multiblock.py) and Apply loaded it. Writes RESULT_MULTIBLOCK into the output folder
(the last line says 'passed'); any failure is written there too.

What is drawn is checked against the numbers behind it: the sampler's mass shares, the
X-ray image's Estimate and Count, and the screenshot's pixels read back through the
view's own colour map.
"""
import os
import time
import traceback

import numpy as np
from paraview import servermanager as sm
from paraview import simple
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

OUTPUT = os.environ['METROPOLIS_GUI_OUTPUT']
VTM = os.path.join(OUTPUT, 'two_wavelets.vtm')
POINTS = 1000000
RAMP = [100.0, 0.0, 0.5, 0.0, 260.0, 1.0, 0.5, 0.0]   # RTData 100 -> 0, 260 -> 1
# 0.5 world units per pixel over the plane x [-10, 38], y [-10, 12]: about 400 points
# in a lit pixel, so the picture is the volume and not the noise.
RESOLUTION = [96, 44]


class Log:
    def __init__(self, path):
        self.file = open(path, 'w')

    def say(self, text):
        self.file.write(text + '\n')
        self.file.flush()
        print(text, flush=True)

    def check(self, condition, text):
        if not condition:
            raise AssertionError(text)
        self.say('ok   ' + text)


def field(data, name):
    a = data.GetFieldData().GetArray(name)
    if a is None:
        raise AssertionError(f'no field array {name}')
    return vtk_to_numpy(a).astype(np.float64).ravel()


def leaves(composite):
    """{flat index: data set} of a composite data set."""
    result = {}
    it = composite.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        result[it.GetCurrentFlatIndex()] = it.GetCurrentDataObject()
        it.GoToNextItem()
    return result


def exact_mass(image, ramp):
    """Mass of the trilinear interpolant of ramp(RTData) at the points (PreClassification):
    a cell's mass is the mean of its 8 vertex densities times its volume."""
    nx, ny, nz = image.GetDimensions()
    scalars = vtk_to_numpy(image.GetPointData().GetArray('RTData')).astype(np.float64)
    r = np.interp(scalars, ramp[0::4], ramp[1::4]).reshape(nz, ny, nx)
    mean = sum(r[c:nz - 1 + c, b:ny - 1 + b, a:nx - 1 + a]
               for a in (0, 1) for b in (0, 1) for c in (0, 1)) / 8.0
    return float(mean.sum() * np.prod(image.GetSpacing()))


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
    return vtk_to_numpy(colours)[:, :3].astype(np.int64).reshape(values.shape + (3,))


def pixel_positions(view, shape):
    """World x, y of each screenshot pixel's centre, and a pixel's area: the 2-D view looks
    down -z with a parallel projection, 2 x the camera's parallel scale world units high."""
    h, w = shape
    camera = view.GetActiveCamera()
    size = 2.0 * camera.GetParallelScale() / h
    fx, fy, _ = camera.GetFocalPoint()
    x = fx + (np.arange(w) + 0.5 - w / 2.0) * size
    y = fy + (np.arange(h) + 0.5 - h / 2.0) * size
    xx, yy = np.meshgrid(x, y)
    return xx, yy, size * size


def drawn_texels(image, xx, yy):
    """(i, j) of the texel the Slice representation draws at world (x, y), where it draws
    the image at all, and where (x, y) is within 2% of a texel of a texel edge (a tie the
    rasteriser may break either way). It draws the W x H texels of point data over the
    points' bounds, origin to origin + (W - 1) du (vtkPVImageSliceMapper), so a drawn
    texel is (W - 1) / W pixels wide: half a pixel inside the image plane at its edges."""
    (ox, oy, _), (du, dv, _) = image.GetOrigin(), image.GetSpacing()
    w, h, _ = image.GetDimensions()
    s = (xx - ox) / ((w - 1) * du) * w
    t = (yy - oy) / ((h - 1) * dv) * h
    on = (s >= 0) & (s < w) & (t >= 0) & (t < h)
    tie = (np.abs(s - np.round(s)) < 0.02) | (np.abs(t - np.round(t)) < 0.02)
    i = np.where(on, np.floor(s), 0).astype(np.int64)
    j = np.where(on, np.floor(t), 0).astype(np.int64)
    return i, j, on, tie


def block_texels(image, bounds):
    """Texel ranges (i0, i1, j0, j1) holding every point of a leaf with these bounds (the
    default view: plane u, v = world x, y; the far edge belongs to the last texel)."""
    (ox, oy, _), (du, dv, _) = image.GetOrigin(), image.GetSpacing()
    w, h, _ = image.GetDimensions()

    def index(value, origin, step, n):
        return int(min(n - 1, max(0, np.floor((value - (origin - step / 2)) / step))))

    return (index(bounds[0], ox, du, w), index(bounds[1], ox, du, w),
            index(bounds[2], oy, dv, h), index(bounds[3], oy, dv, h))


def check_opened(log, reader, view):
    """File > Open: the dialog's reader on the file, applied and shown by Apply. Returns
    the blocks {flat index: image}."""
    session = sm.ActiveConnection.Session
    factory = sm.vtkSMProxyManager.GetProxyManager().GetReaderFactory()
    log.check(factory.CanReadFile(VTM, session) and
              reader.GetXMLName() == factory.GetReaderName() == 'XMLMultiBlockDataReader'
              and list(reader.FileName) == [VTM],
              'File > Open: the dialog made the reader the factory picks for .vtm '
              '(XMLMultiBlockDataReader) on two_wavelets.vtm')
    log.check(simple.GetDisplayProperties(reader, view).Visibility == 1,
              'Apply showed the file in the render view')
    data = sm.Fetch(reader)
    blocks = leaves(data)
    log.check(data.IsA('vtkMultiBlockDataSet') and len(blocks) == 2 and
              all(b.IsA('vtkImageData') for b in blocks.values()),
              'the file is a multiblock of two image blocks')
    return blocks


def check_sampler(log, sampler, blocks):
    """One cloud over both blocks, the budget shared by mass. Returns (LeafMass,
    LeafNumberOfPoints) by flat index and TotalMass."""
    cloud = sm.Fetch(sampler)
    log.check(cloud.IsA('vtkPolyData') and cloud.GetNumberOfPoints() == POINTS,
              f'the sampler\'s points: one vtkPolyData of {POINTS}')
    index = vtk_to_numpy(cloud.GetPointData().GetArray('CompositeIndex')).ravel()
    keys = field(cloud, 'LeafCompositeIndex').astype(int).tolist()
    leaf_mass = dict(zip(keys, field(cloud, 'LeafMass')))
    leaf_n = dict(zip(keys, field(cloud, 'LeafNumberOfPoints').astype(int)))
    total = field(cloud, 'TotalMass')[0]
    masses = {k: exact_mass(b, RAMP) for k, b in blocks.items()}
    log.say(f'blocks {sorted(blocks)}: LeafMass {leaf_mass}, exact {masses}, '
            f'LeafNumberOfPoints {leaf_n}, TotalMass {total}')
    log.check(sorted(keys) == sorted(blocks) and
              all(abs(leaf_mass[k] - masses[k]) <= 1e-9 * masses[k] for k in blocks),
              'LeafMass is each block\'s exact mass (numpy, 1e-9)')
    log.check(abs(sum(leaf_mass.values()) - total) <= 1e-9 * total,
              'TotalMass is the sum of the blocks\' masses (1e-9)')
    log.check(all(abs(leaf_n[k] - leaf_mass[k] * POINTS / total) <= 1.0 and
                  leaf_n[k] == int((index == k).sum()) for k in blocks),
              'points per block: the share of its mass, N LeafMass / TotalMass, within 1 '
              '(and as many points carry its CompositeIndex)')
    density = leaves(sm.Fetch(sampler, idx=1))
    log.check(sorted(density) == sorted(blocks) and
              all(b.GetPointData().GetArray('Density') is not None and
                  b.GetPointData().GetArray('Density').GetNumberOfTuples() ==
                  b.GetNumberOfPoints() and b.GetCellData().GetArray('Density') is None
                  for b in density.values()),
              'Density Field: the input\'s multiblock structure, rho (Density) at the points '
              'of each block')
    return leaf_mass, leaf_n, total


def check_image(log, image, blocks, leaf_n, total):
    """X-ray: the image integrates to TotalMass and each block's points lie in its pixels."""
    (du, dv, _), (w, h, _) = image.GetSpacing(), image.GetDimensions()
    estimate = vtk_to_numpy(image.GetPointData().GetArray('Estimate')).reshape(h, w)
    count = vtk_to_numpy(image.GetPointData().GetArray('Count')).reshape(h, w)
    log.check([w, h] == RESOLUTION and abs(estimate.sum() * du * dv - total) <= 1e-9 * total,
              'X-ray: sum Estimate x pixel area = TotalMass (1e-9)')
    log.check(field(image, 'ViewRight').tolist() == [1.0, 0.0, 0.0] and
              field(image, 'ViewUp').tolist() == [0.0, 1.0, 0.0],
              'the image plane is world x, y (default view)')
    inside = np.zeros((h, w), bool)
    for k, block in blocks.items():
        i0, i1, j0, j1 = block_texels(image, block.GetBounds())
        inside[j0:j1 + 1, i0:i1 + 1] = True
        log.check(int(count[j0:j1 + 1, i0:i1 + 1].sum()) == leaf_n[k] and
                  abs(estimate[j0:j1 + 1, i0:i1 + 1].sum() * du * dv -
                      leaf_n[k] * total / POINTS) <= 1e-9 * total,
                  f'block {k}: its pixels hold its LeafNumberOfPoints and their Estimate '
                  f'integrates to LeafNumberOfPoints x TotalMass / N')
    log.check(not count[~inside].any(), 'no counts outside the blocks\' pixels')


def take_screenshot(view, xray, image):
    """The image alone in the 2-D view, framed, saved at the view's own size (a screenshot
    of another size is rendered larger and resampled, which blends pixels)."""
    import metropolis_sampling
    for proxy in simple.GetSources().values():
        simple.Hide(proxy, view)
    view.UseColorPaletteForBackground = 0
    view.Background = [0, 0, 0]
    view.OrientationAxesVisibility = 0
    view.UseFXAA = 0   # on in the GUI by default: it blends the pixels along texel edges
    metropolis_sampling.show_image(xray, view)
    simple.Render(view)   # the first render after Show resets the camera: frame after it
    bounds, (du, dv, _) = image.GetBounds(), image.GetSpacing()
    aspect = view.ViewSize[0] / view.ViewSize[1]
    view.CameraParallelScale = 0.55 * max(bounds[3] - bounds[2] + dv,
                                          (bounds[1] - bounds[0] + du) / aspect)
    simple.Render(view)
    png = os.path.join(OUTPUT, 'gui_multiblock_xray.png')
    simple.SaveScreenshot(png, view, ImageResolution=list(view.ViewSize))
    return read_rgb(png)


def grey_levels(lut, top):
    """For each grey level the colour map paints, the mean Intensity of the values it
    paints that grey and half the width of their range (the most the mean is off by)."""
    values = np.linspace(0.0, top, 4097)
    grey = mapped(lut, values)[:, 0]
    level = np.full(256, np.nan)
    half_width = np.full(256, np.nan)
    for g in np.unique(grey):
        painted = values[grey == g]
        level[g] = painted.mean()
        half_width[g] = 0.5 * (painted.max() - painted.min() + values[1])
    return level, half_width


def check_screenshot(log, view, xray, image, blocks, leaf_mass, total):
    """What the view draws: the screenshot read back through the view's colour map, pixel
    by pixel against the image, and block by block against the sampler's masses."""
    rgb = take_screenshot(view, xray, image)
    (du, dv, _), (w, h, _) = image.GetSpacing(), image.GetDimensions()
    intensity = vtk_to_numpy(image.GetPointData().GetArray('Intensity')).reshape(h, w)
    lut = simple.GetColorTransferFunction('Intensity').GetClientSideObject()
    xx, yy, pixel_area = pixel_positions(view, rgb.shape[:2])
    ii, jj, on_image, tie = drawn_texels(image, xx, yy)
    compared = on_image & ~tie
    expected = mapped(lut, intensity)[jj[compared], ii[compared]]
    agree = np.abs(rgb[compared] - expected).max(axis=1) <= 1
    log.say(f'screenshot {rgb.shape[1]} x {rgb.shape[0]}: {on_image.sum()} pixels on the '
            f'image, {agree.sum()} of the {compared.sum()} off texel edges the colour of '
            f'their texel')
    log.check(agree.all(), 'the screenshot is the image: each pixel has the colour map\'s '
              'colour of the Intensity of the texel drawn there (to 1 level)')
    log.check(not rgb[~on_image].any(), 'around the image the view is black')
    # Back from colour to Estimate: times the area of the image plane under a pixel, the
    # screenshot's brightness over a block is the mass the view draws there.
    level, half_width = grey_levels(lut, float(xray.MaximumIntensity))
    per_intensity = field(image, 'MaximumEstimate')[0] / xray.MaximumIntensity
    plane_area = pixel_area * w / (w - 1) * h / (h - 1)
    over_blocks = np.zeros(rgb.shape[:2], bool)
    for k, block in blocks.items():
        # Where the block projects: its bounds, widened by what binning (a pixel) and the
        # Slice representation's squeeze (half a pixel) move a point by.
        b = block.GetBounds()
        over = ((xx >= b[0] - 1.5 * du) & (xx <= b[1] + 1.5 * du) &
                (yy >= b[2] - 1.5 * dv) & (yy <= b[3] + 1.5 * dv))
        over_blocks |= over
        greys = rgb[:, :, 0][over]
        mass = level[greys].sum() * per_intensity * plane_area
        # Off by at most the grey levels' half widths, and the block's points by one
        # from N LeafMass / TotalMass (checked above).
        bound = half_width[greys].sum() * per_intensity * plane_area + total / POINTS
        log.say(f'block {k}: {over.sum()} pixels, {(greys > 20).mean():.2f} lit, drawn '
                f'mass {mass:.3f}, LeafMass {leaf_mass[k]:.3f}, bound {bound:.3f}')
        log.check(not np.isnan(mass) and abs(mass - leaf_mass[k]) <= bound,
                  f'block {k}: a bright region where it projects, whose brightness x area '
                  f'is its LeafMass (within the colour quantisation)')
    log.check(not rgb[~over_blocks].any(), 'between and around the blocks the view is black')


def run(log):
    start = time.time()
    try:
        import metropolis_sampling
    except ImportError:   # test_gui.py stopped before loading the plugin
        simple.LoadPlugin(os.environ['METROPOLIS_PLUGIN'], remote=False)
        import metropolis_sampling
    view = simple.GetActiveView()
    reader = simple.GetActiveSource()
    blocks = check_opened(log, reader, view)
    # The sampler on the multiblock, the array's opacity function as the density.
    opacity = simple.GetOpacityTransferFunction('RTData')
    opacity.Points = RAMP
    sampler = metropolis_sampling.sampler(reader, Scalars=['POINTS', 'RTData'],
                                          TransferFunction=opacity, NumberOfPoints=POINTS)
    leaf_mass, leaf_n, total = check_sampler(log, sampler, blocks)
    # Its X-ray image, with the composite density field as Source.
    xray = metropolis_sampling.accumulator(sampler, RenderingModel='XRay',
                                           Resolution=RESOLUTION)
    image = sm.Fetch(xray)
    check_image(log, image, blocks, leaf_n, total)
    check_screenshot(log, view, xray, image, blocks, leaf_mass, total)
    log.say(f'the multiblock case took {time.time() - start:.1f} s after Apply')
    log.say('passed')


log = Log(os.path.join(OUTPUT, 'RESULT_MULTIBLOCK'))
try:
    run(log)
except Exception:
    log.say('FAILED\n' + traceback.format_exc())
log.file.close()
