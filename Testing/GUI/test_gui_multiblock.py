"""The multiblock case of the GUI test: run by the GUI's Python shell (Run Script, played by
multiblock.xml) after the File > Open dialog opened two_wavelets.vtm (written by
write_multiblock.py) and Apply loaded it. Writes RESULT_MULTIBLOCK into the output folder
(the last line says 'passed'); any failure is written there too.

What is drawn is checked against the numbers behind it: the sampler's mass shares, the
X-ray image's Estimate and Count, and the screenshot's pixels read back through the
view's own colour map.
"""
import os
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
SCREENSHOT = [1000, 500]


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


def texel_of_pixels(view, image, shape):
    """(i, j) of the image texel under each screenshot pixel's centre: the 2-D view looks
    down -z with a parallel projection, 2 x CameraParallelScale world units high."""
    h, w = shape
    size = 2.0 * view.CameraParallelScale / h
    fx, fy = view.CameraFocalPoint[:2]
    x = fx + (np.arange(w) + 0.5 - w / 2.0) * size
    y = fy + (np.arange(h) + 0.5 - h / 2.0) * size
    (ox, oy, _), (du, dv, _) = image.GetOrigin(), image.GetSpacing()
    i = np.floor((x - (ox - du / 2)) / du).astype(np.int64)
    j = np.floor((y - (oy - dv / 2)) / dv).astype(np.int64)
    ii, jj = np.meshgrid(i, j)
    return ii, jj, size * size


def block_texels(image, bounds):
    """Texel ranges (i0, i1, j0, j1) holding every point of a leaf with these bounds (the
    default view: plane u, v = world x, y; the far edge belongs to the last texel)."""
    (ox, oy, _), (du, dv, _) = image.GetOrigin(), image.GetSpacing()
    w, h, _ = image.GetDimensions()

    def index(value, origin, step, n):
        return int(min(n - 1, max(0, np.floor((value - (origin - step / 2)) / step))))

    return (index(bounds[0], ox, du, w), index(bounds[1], ox, du, w),
            index(bounds[2], oy, dv, h), index(bounds[3], oy, dv, h))


def run(log):
    say, check = log.say, log.check
    import metropolis_sampling
    view = simple.GetActiveView()
    reader = simple.GetActiveSource()

    # File > Open: the dialog's reader on the file, applied and shown by Apply.
    session = sm.ActiveConnection.Session
    factory = sm.vtkSMProxyManager.GetProxyManager().GetReaderFactory()
    check(factory.CanReadFile(VTM, session) and
          reader.GetXMLName() == factory.GetReaderName() == 'XMLMultiBlockDataReader' and
          list(reader.FileName) == [VTM],
          'File > Open: the dialog made the reader the factory picks for .vtm '
          '(XMLMultiBlockDataReader) on two_wavelets.vtm')
    check(simple.GetDisplayProperties(reader, view).Visibility == 1,
          'Apply showed the file in the render view')
    data = sm.Fetch(reader)
    blocks = leaves(data)
    check(data.IsA('vtkMultiBlockDataSet') and len(blocks) == 2 and
          all(b.IsA('vtkImageData') for b in blocks.values()),
          'the file is a multiblock of two image blocks')
    masses = {k: exact_mass(b, RAMP) for k, b in blocks.items()}

    # The sampler on the multiblock, with the array's opacity function as density.
    ramp = simple.GetOpacityTransferFunction('RTData')
    ramp.Points = RAMP
    sampler = metropolis_sampling.sampler(reader, Scalars=['POINTS', 'RTData'],
                                          TransferFunction=ramp, NumberOfPoints=POINTS)
    cloud = sm.Fetch(sampler)
    check(cloud.IsA('vtkPolyData') and cloud.GetNumberOfPoints() == POINTS,
          f'the sampler\'s points: one vtkPolyData of {POINTS}')
    index = vtk_to_numpy(cloud.GetPointData().GetArray('CompositeIndex')).ravel()
    keys = field(cloud, 'LeafCompositeIndex').astype(int).tolist()
    leaf_mass = dict(zip(keys, field(cloud, 'LeafMass')))
    leaf_n = dict(zip(keys, field(cloud, 'LeafNumberOfPoints').astype(int)))
    total = field(cloud, 'TotalMass')[0]
    say(f'blocks {sorted(blocks)}: LeafMass {leaf_mass}, exact {masses}, '
        f'LeafNumberOfPoints {leaf_n}, TotalMass {total}')
    check(sorted(keys) == sorted(blocks) and
          all(abs(leaf_mass[k] - masses[k]) <= 1e-9 * masses[k] for k in blocks),
          'LeafMass is each block\'s exact mass (numpy, 1e-9)')
    check(abs(sum(leaf_mass.values()) - total) <= 1e-9 * total,
          'TotalMass is the sum of the blocks\' masses (1e-9)')
    check(all(abs(leaf_n[k] - leaf_mass[k] * POINTS / total) <= 1.0 and
              leaf_n[k] == int((index == k).sum()) for k in blocks),
          'points per block: the share of its mass, N LeafMass / TotalMass, within 1 '
          '(and as many points carry its CompositeIndex)')
    density_field = sm.Fetch(sampler, idx=1)
    check(density_field.IsA('vtkMultiBlockDataSet') and
          all(b.GetCellData().GetArray('Density') is not None
              for b in leaves(density_field).values()) and
          sorted(leaves(density_field)) == sorted(blocks),
          'Density Field: the input\'s multiblock structure, Density in each block')

    # The X-ray image of the cloud with the composite density field as Source.
    xray = metropolis_sampling.accumulator(sampler, RenderingModel='XRay',
                                           Resolution=RESOLUTION)
    image = sm.Fetch(xray)
    (du, dv, _), (w, h, _) = image.GetSpacing(), image.GetDimensions()
    estimate = vtk_to_numpy(image.GetPointData().GetArray('Estimate')).reshape(h, w)
    count = vtk_to_numpy(image.GetPointData().GetArray('Count')).reshape(h, w)
    intensity = vtk_to_numpy(image.GetPointData().GetArray('Intensity')).reshape(h, w)
    check([w, h] == RESOLUTION and abs(estimate.sum() * du * dv - total) <= 1e-9 * total,
          'X-ray: sum Estimate x pixel area = TotalMass (1e-9)')
    check(all(field(image, name).tolist() == [1.0, 0.0, 0.0] if name == 'ViewRight'
              else field(image, name).tolist() == [0.0, 1.0, 0.0]
              for name in ('ViewRight', 'ViewUp')),
          'the image plane is world x, y (default view)')
    rects = {k: block_texels(image, blocks[k].GetBounds()) for k in blocks}
    inside = np.zeros((h, w), bool)
    for k, (i0, i1, j0, j1) in rects.items():
        inside[j0:j1 + 1, i0:i1 + 1] = True
        check(int(count[j0:j1 + 1, i0:i1 + 1].sum()) == leaf_n[k] and
              abs(estimate[j0:j1 + 1, i0:i1 + 1].sum() * du * dv -
                  leaf_n[k] * total / POINTS) <= 1e-9 * total,
              f'block {k}: its pixels hold its LeafNumberOfPoints and their Estimate '
              f'integrates to LeafNumberOfPoints x TotalMass / N')
    check(not count[~inside].any(), 'no counts outside the blocks\' pixels')

    # What the view draws: the screenshot read back through the view's colour map.
    for proxy in simple.GetSources().values():
        simple.Hide(proxy, view)
    view.UseColorPaletteForBackground = 0
    view.Background = [0, 0, 0]
    view.OrientationAxesVisibility = 0
    metropolis_sampling.show_image(xray, view)
    simple.Render(view)
    png = os.path.join(OUTPUT, 'gui_multiblock_xray.png')
    simple.SaveScreenshot(png, view, ImageResolution=SCREENSHOT)
    rgb = read_rgb(png)
    lut = simple.GetColorTransferFunction('Intensity').GetClientSideObject()
    ii, jj, pixel_area = texel_of_pixels(view, image, rgb.shape[:2])
    on_image = (ii >= 0) & (ii < w) & (jj >= 0) & (jj < h)
    expected = mapped(lut, intensity)[jj[on_image], ii[on_image]]
    agree = np.abs(rgb[on_image] - expected).max(axis=1) <= 1
    np.savez(os.path.join(OUTPUT, 'dbg.npz'), rgb=rgb, ii=ii, jj=jj, intensity=intensity, mappedI=mapped(lut, intensity), scale=view.CameraParallelScale, fp=list(view.CameraFocalPoint), origin=image.GetOrigin(), spacing=image.GetSpacing())
    say(f'screenshot {rgb.shape[1]} x {rgb.shape[0]}: {on_image.sum()} pixels on the '
        f'image, {agree.mean():.4f} of them the colour of the texel under them')
    check(agree.mean() > 0.99, 'the screenshot shows the image: its pixels have the colour '
          'map\'s colour of the Intensity of the texel under them (to 1 level)')
    check(not rgb[~on_image].any(), 'around the image the view is black')
    # Back from colour to Estimate: each grey level stands for the mean Intensity of the
    # values the colour map paints that grey, so the screenshot's brightness over a block,
    # times the pixel area, is the mass the view draws there.
    ramp_values = np.linspace(0.0, float(xray.MaximumIntensity), 4097)
    grey = mapped(lut, ramp_values)[:, 0]
    level = np.array([ramp_values[grey == g].mean() if (grey == g).any() else np.nan
                      for g in range(256)])
    drawn = level[rgb[:, :, 0]] * field(image, 'MaximumEstimate')[0] / xray.MaximumIntensity
    on_texel = np.zeros(rgb.shape[:2], bool)
    on_texel[on_image] = inside[jj[on_image], ii[on_image]]
    check(not np.isnan(drawn[on_image]).any() and not rgb[on_image & ~on_texel].any(),
          'between and around the blocks the image is black')
    for k, (i0, i1, j0, j1) in rects.items():
        over = np.zeros(rgb.shape[:2], bool)
        over[on_image] = ((ii[on_image] >= i0) & (ii[on_image] <= i1) &
                          (jj[on_image] >= j0) & (jj[on_image] <= j1))
        mass = drawn[over].sum() * pixel_area
        lit = (rgb[over].max(axis=1) > 20).mean()
        say(f'block {k}: {over.sum()} pixels, {lit:.2f} lit, drawn mass {mass:.2f}, '
            f'LeafMass {leaf_mass[k]:.2f}')
        check(abs(mass - leaf_mass[k]) <= 0.02 * leaf_mass[k] and lit > 0.8,
              f'block {k}: a bright region where it projects; its brightness x area is '
              f'its LeafMass (2%)')
    say('passed')


log = Log(os.path.join(OUTPUT, 'RESULT_MULTIBLOCK'))
try:
    run(log)
except Exception:
    log.say('FAILED\n' + traceback.format_exc())
log.file.close()
