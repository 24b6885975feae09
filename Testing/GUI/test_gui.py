"""Runs inside the ParaView application (paraview --script=...), driven by run_gui_test.sh.

The plugin is loaded as the GUI's plugin manager does; the filters are created through
the same server-manager controller the GUI's Apply uses, shown in the GUI's own render
view, and screenshots are saved and checked for structure. Writes RESULT (the last line
says 'passed') into the output folder; any failure is written there too. The multiblock
case follows it in the same application, played through the widgets (multiblock.xml,
test_gui_multiblock.py).
"""
import os
import sys
import traceback

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm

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


def read_png(path):
    """(width, height, lit(i, j)): lit is True where a pixel is not black."""
    from vtkmodules.vtkIOImage import vtkPNGReader
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    w, h, _ = image.GetDimensions()
    scalars = image.GetPointData().GetScalars()
    comps = min(3, scalars.GetNumberOfComponents())
    return w, h, lambda i, j: max(scalars.GetTuple(i + w * j)[:comps]) > 20


def lit_fraction(lit, i0, i1, j0, j1, step=2):
    cells = [(i, j) for i in range(i0, i1, step) for j in range(j0, j1, step)]
    return sum(lit(i, j) for i, j in cells) / len(cells)


def screenshot_stats(path):
    """Fractions of foreground (non-black) pixels: whole image, centre box, corner boxes."""
    w, h, lit = read_png(path)

    def fraction(i0, i1, j0, j1, step=2):
        return lit_fraction(lit, i0, i1, j0, j1, step)

    bw, bh = w // 12, h // 12
    corners = max(fraction(0, bw, 0, bh), fraction(w - bw, w, 0, bh),
                  fraction(0, bw, h - bh, h), fraction(w - bw, w, h - bh, h))
    centre = fraction(w // 2 - bw, w // 2 + bw, h // 2 - bh, h // 2 + bh)
    return fraction(0, w, 0, h, 4), centre, corners


def third_stats(path, k):
    """Centre and corner lit fractions of the k-th third (left to right) of a screenshot."""
    w, h, lit = read_png(path)
    x0, x1 = k * w // 3, (k + 1) * w // 3

    def fraction(i0, i1, j0, j1):
        return lit_fraction(lit, i0, i1, j0, j1)

    bw, bh = (x1 - x0) // 12, h // 12
    cx = (x0 + x1) // 2
    centre = fraction(cx - bw, cx + bw, h // 2 - bh, h // 2 + bh)
    corners = max(fraction(x0 + 2, x0 + bw, 2, bh), fraction(x1 - bw, x1 - 2, h - bh, h - 2))
    return centre, corners


def colourful_fraction(path):
    from vtkmodules.vtkIOImage import vtkPNGReader
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    scalars = reader.GetOutput().GetPointData().GetScalars()
    n = scalars.GetNumberOfTuples()
    colourful = 0
    for i in range(0, n, 7):
        t = scalars.GetTuple(i)[:3]
        colourful += max(t) - min(t) > 40
    return colourful / len(range(0, n, 7))


def run_macro(name):
    path = os.path.join(MACROS, name)
    with open(path) as f:
        code = compile(f.read(), path, 'exec')
    exec(code, {'__name__': '__main__'})


SAMPLER_GROUPS = {
    'Density': ['Scalars', 'TransferFunction', 'ColorTransferFunction', 'Classification',
                'ScalarComponent'],
    'Sampling': ['NumberOfPoints', 'Seed', 'SamplingMethod', 'ProposalRules', 'StepLength',
                 'JumpInterval', 'BurnIn', 'NumberOfChains'],
    'Output': ['OutputPointsPrecision', 'GenerateVertices'],
    'Performance': ['NumberOfThreads', 'UseImageFastPath', 'UseTetrahedralFastPath'],
}
ACCUMULATOR_GROUPS = {
    'Model': ['RenderingModel', 'AttenuationA', 'UseColors'],
    'Image': ['ViewDirection', 'ViewUp', 'Resolution', 'MaximumIntensity'],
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
    Render(view)
    png = os.path.join(OUTPUT, 'gui_attenuatedilluminant_rgb.png')
    SaveScreenshot(png, view, ImageResolution=[500, 500])
    check(colourful_fraction(png) > 0.05, 'the colour image is in colour')
    Hide(coloured, view)
    # Streaming in the application: the image formed in 4 passes (the pipeline executes
    # the sampler once per pass) is shown like the others and is the one-pass image.
    whole = ParticleImageAccumulator(Input=OutputPort(sampler, 0), Source=OutputPort(sampler, 1),
                                     RenderingModel='Illuminant')
    streamed = ParticleImageAccumulator(Input=OutputPort(sampler, 0),
                                        Source=OutputPort(sampler, 1),
                                        RenderingModel='Illuminant', NumberOfPasses=4)
    metropolis_sampling.show_image(streamed, view)
    Render(view)
    png = os.path.join(OUTPUT, 'gui_streamed.png')
    SaveScreenshot(png, view, ImageResolution=[500, 500])
    total, centre, corners = screenshot_stats(png)
    check(0.05 < total < 0.95 and centre > 0.5 and corners < 0.05,
          'streamed: the image shows the funnel')
    counts = [sm.Fetch(p).GetPointData().GetArray('Count') for p in (whole, streamed)]
    check(counts[0].GetNumberOfTuples() == 64 * 64 and
          all(counts[0].GetValue(i) == counts[1].GetValue(i) for i in range(64 * 64)),
          'streamed in 4 passes: the counts of the one-pass image')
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

    # The paper's three pictures of the default scene: the macro with nothing selected.
    SetActiveSource(None)
    run_macro('Metropolis_Paper_Figures.py')
    figures = {metropolis_sampling.MODELS[p.SMProxy.GetProperty('RenderingModel').GetElement(0)]: p
               for p in GetSources().values()
               if p.GetXMLName() == 'ParticleImageAccumulator'
               and p.Input.GetDataInformation().GetNumberOfPoints() == 10000000}
    check(len(figures) == 3, 'macro: three accumulators on the 10M points')
    metropolis_sampling.show_figures(figures, view, aspect=3.0)
    SaveScreenshot(os.path.join(OUTPUT, 'gui_paper_figures_jet.png'), view,
                   ImageResolution=[1200, 400])
    # The structure check on grey (Jet paints empty pixels dark blue).
    GetColorTransferFunction('Intensity').ApplyPreset('Grayscale', True)
    Render(view)
    png = os.path.join(OUTPUT, 'gui_paper_figures.png')
    SaveScreenshot(png, view, ImageResolution=[1200, 400])
    thirds = [third_stats(png, k) for k in range(3)]
    say('paper figures: ' + ', '.join(f'centre {c:.2f} corners {k:.2f}' for c, k in thirds))
    check(all(c > 0.5 and k < 0.05 for c, k in thirds), 'macro: three pictures of the funnel')
    sampler10m = [p for p in GetSources().values() if p.GetXMLName() == 'MetropolisPointSampler'
                  and p.NumberOfPoints == 10000000]
    check(len(sampler10m) == 1, 'macro: the default scene is sampled with 10M points')
    say('passed')


try:
    run()
except Exception:
    say('FAILED\n' + traceback.format_exc())
log.close()
