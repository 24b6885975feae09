"""Runs inside the ParaView application (paraview --script=...), driven by run_gui_test.sh.

The plugin is loaded as the GUI's plugin manager does; the filters are created through
the same server-manager controller the GUI's Apply uses, shown in the GUI's own render
view, and screenshots are saved and checked for structure. Writes RESULT (the last line
says 'passed') into the output folder; any failure is written there too.
"""
import os
import sys
import traceback

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm

PLUGIN = os.environ['METROPOLIS_PLUGIN']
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


def screenshot_stats(path):
    """Fractions of foreground (non-black) pixels: whole image, centre box, corner boxes."""
    from vtkmodules.vtkIOImage import vtkPNGReader
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    w, h, _ = image.GetDimensions()
    scalars = image.GetPointData().GetScalars()
    comps = scalars.GetNumberOfComponents()

    def lit(i, j):
        t = scalars.GetTuple(i + w * j)
        return max(t[:min(3, comps)]) > 20

    def fraction(i0, i1, j0, j1, step=2):
        cells = [(i, j) for i in range(i0, i1, step) for j in range(j0, j1, step)]
        return sum(lit(i, j) for i, j in cells) / len(cells)

    bw, bh = w // 12, h // 12
    corners = max(fraction(0, bw, 0, bh), fraction(w - bw, w, 0, bh),
                  fraction(0, bw, h - bh, h), fraction(w - bw, w, h - bh, h))
    centre = fraction(w // 2 - bw, w // 2 + bw, h // 2 - bh, h // 2 + bh)
    return fraction(0, w, 0, h, 4), centre, corners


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

    view = GetActiveViewOrCreate('RenderView')
    view.ViewSize = [600, 500]
    view.UseColorPaletteForBackground = 0
    view.Background = [0, 0, 0]
    view.OrientationAxesVisibility = 0

    tornado = TornadoSource(Dimensions=[64, 64, 64])
    funnel = GetOpacityTransferFunction('VelocityMagnitude')
    funnel.Points = [0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0]
    sampler = MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                     TransferFunction=funnel, NumberOfPoints=300000)
    display = Show(sampler, view)
    Hide(tornado, view)
    check(display.Representation == 'Point Gaussian', 'the cloud shows as Point Gaussian')
    check(list(display.ColorArrayName) == ['POINTS', 'Density'], 'coloured by Density')
    field = GetDisplayProperties(OutputPort(sampler, 1), view)
    check(field.Representation == 'Outline', 'the density field shows as an outline')
    view.CameraPosition = [31.5, 31.5, 200.0]
    view.CameraFocalPoint = [31.5, 31.5, 31.5]
    view.CameraViewUp = [0, 1, 0]
    view.CameraParallelProjection = 1
    ResetCamera(view)
    Render(view)
    cloud_png = os.path.join(OUTPUT, 'gui_cloud.png')
    SaveScreenshot(cloud_png, view, ImageResolution=[600, 500])
    total, centre, corners = screenshot_stats(cloud_png)
    say(f'cloud screenshot: {total:.2f} lit, centre {centre:.2f}, corners {corners:.2f}')
    check(0.05 < total < 0.9 and centre > 0.5 and corners < 0.05,
          'the cloud lies where the density is (lit centre, dark corners)')

    # Editing the opacity function (what the Color Map Editor does) changes the points.
    mass = sampler.FieldData['TotalMass'].GetRange()[0]
    funnel.Points = [0.0, 0.0, 0.5, 0.0, 0.27, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0]
    Render(view)
    check(sampler.FieldData['TotalMass'].GetRange()[0] < mass,
          'editing the opacity function re-samples')
    funnel.Points = [0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0]

    # The three images, shown in the render view like the paper's figures.
    Hide(sampler, view)
    Hide(OutputPort(sampler, 1), view)
    for model in metropolis_sampling.MODELS:
        accumulator = ParticleImageAccumulator(Input=OutputPort(sampler, 0),
                                               Source=OutputPort(sampler, 1),
                                               RenderingModel=model, AttenuationA=50)
        shown = metropolis_sampling.show_image(accumulator, view)
        check(shown.Representation == 'Slice', f'{model}: the image shows as a slice')
        check(view.InteractionMode == '2D', f'{model}: the view is 2-D')
        Render(view)
        png = os.path.join(OUTPUT, f'gui_{model.lower()}.png')
        SaveScreenshot(png, view, ImageResolution=[500, 500])
        total, centre, corners = screenshot_stats(png)
        say(f'{model} screenshot: {total:.2f} lit, centre {centre:.2f}, corners {corners:.2f}')
        check(0.05 < total < 0.95 and centre > 0.5 and corners < 0.05,
              f'{model}: the image shows the funnel')
        info = accumulator.GetDataInformation()
        check(info.GetExtent() == (0, 63, 0, 63, 0, 0), f'{model}: 64 x 64 from the grid')
        Hide(accumulator, view)
    view.InteractionMode = '3D'
    view.CameraParallelProjection = 0
    Show(sampler, view)

    # Render what the user looks at: an oblique camera drives the accumulator.
    SetActiveView(view)
    view.CameraPosition = [150.0, -80.0, 120.0]
    view.CameraFocalPoint = [31.5, 31.5, 31.5]
    view.CameraViewUp = [0, 0, 1]
    Render(view)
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
    say('passed')


try:
    run()
except Exception:
    say('FAILED\n' + traceback.format_exc())
log.close()
