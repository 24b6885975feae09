"""The route test's checks, run by the GUI's Python shell (Run Script, played by route.xml)
seven times: after the volume is opened; after the user's four clicks (Filters >
Alphabetical > Metropolis Point Sampler, Apply); after the user dragged in the view; to
edit the array's opacity function as the Color Map Editor does (nothing may run); and
after the user clicked Apply (the sampler runs once, with the edited function); after
the user made a Particle Image Accumulator on the sampler (no dialog, the grid found, the
image in grey); after the user picked Illuminant with coloured particles (the colour image
shown in colour). Writes RESULT_ROUTE into the output folder (the last line says 'passed'
after the seventh run);
any failure is written there too.

What is drawn is checked against the numbers behind it: the screenshot's pixels where the
picture has points against the grey levels of a Particle Image Accumulator set from the
same camera (metropolis_sampling.image_from_camera), before and after the rotation.
"""
import builtins
import os
import sys
import time

import numpy as np
from paraview import servermanager as sm
from paraview import simple
from vtkmodules.vtkCommonCore import vtkCommand

sys.path.insert(0, os.environ['METROPOLIS_GUI_SCRIPTS'])
from gui_stages import OUTPUT, Stages  # noqa: E402

FUNNEL = [0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0]
stages = Stages('ROUTE')
state, say, check = stages.state, stages.say, stages.check


def visible_legends(view, table=None):
    """The titles of the colour legends shown in the view (of one colour map, if given),
    found without making any."""
    return [bar.Title for bar in view.Representations
            if bar.GetXMLName() == 'ScalarBarWidgetRepresentation' and bar.Visibility and
            (table is None or bar.LookupTable == table)]


def sampler_of(view):
    for proxy in simple.GetSources().values():
        if proxy.GetXMLName() == 'MetropolisPointSampler':
            return proxy
    return None


def compare_with_accumulator(view, sampler, name):
    """The screenshot's lit pixels against the accumulator's image for the view's camera
    (in the display's colours: picture_reference.py)."""
    sys.path.insert(0, os.environ['METROPOLIS_TESTING_PYTHON'])
    from picture_reference import expected_picture, screenshot
    view.OrientationAxesVisibility = 0
    size = [int(v) for v in view.ViewSize]
    # What the view shows without the points (its background, the outline): the picture
    # is blended over it with each pixel's opacity.
    display = simple.GetDisplayProperties(sampler, view)
    display.Visibility = 0
    behind = screenshot(view, os.path.join(OUTPUT, 'route_%s_behind.png' % name), size)
    display.Visibility = 1
    shot = screenshot(view, os.path.join(OUTPUT, 'route_%s.png' % name), size)
    h, w = shot.shape[:2]
    lit, expected = expected_picture(sampler, display, view, behind=behind)
    check(lit.shape == (h, w), '%s: the accumulator image is the view size %dx%d' % (name, w, h))
    check(lit.sum() > 0.02 * w * h, '%s: %d of %d pixels hold points' % (name, lit.sum(), w * h))
    # (within one level: 8-bit blending over the background). Pixels where other geometry
    # is drawn (the Density Field's outline) are left out: an edge in front of the cloud
    # hides the particles behind it (PvpythonPictureDepth checks that, pixel for pixel).
    flat = behind.reshape(-1, 3)
    colours, counts = np.unique(flat, axis=0, return_counts=True)
    background = colours[np.argmax(counts)]
    clear = (np.abs(behind - background) <= 1).all(axis=2)
    wrong = lit & clear & (np.abs(shot - expected) > 1).any(axis=2)
    check(clear.mean() > 0.9, '%s: the background is one colour on %.3f of the pixels'
          % (name, clear.mean()))
    if wrong.any():
        say('%s: %d pixels differ, by at most %d; rows %s, columns %s' % (
            name, wrong.sum(), np.abs(shot - expected)[wrong].max(),
            np.unique(np.nonzero(wrong)[0])[:12], np.unique(np.nonzero(wrong)[1])[:12]))
    check(not wrong.any(), '%s: each of the %d lit pixels is drawn as the accumulator gives it '
          '(coloured by %s)' % (name, lit.sum(), display.ColorArrayName[1] or 'nothing: grey'))
    # From the points' positions alone, their attributes re-evaluated by VTK's interpolation
    # of the density field (issue 29's oracle): a wrong Density or scalar on the points
    # changes this picture. Within two levels (the blending, and the attributes at float
    # positions).
    _, from_positions = expected_picture(sampler, display, view, behind=behind, reevaluate=True)
    worst = int(np.abs(shot - from_positions)[lit & clear].max()) if (lit & clear).any() else 0
    check(worst <= 2, '%s: drawn as the points re-evaluated at their positions give it (largest '
          'difference %d levels)' % (name, worst))
    return shot


try:
    view = simple.GetActiveView()
    now = time.time()
    if state['stage'] == 0:
        source = simple.GetActiveSource()
        check(source is not None and source.GetXMLName() == 'XMLImageDataReader',
              'the opened volume is selected')
        state['opened'] = now
    elif state['stage'] == 1:
        sampler = sampler_of(view)
        check(sampler is not None, 'four clicks made a Metropolis Point Sampler')
        display = simple.GetDisplayProperties(sampler, view)
        check(display.Representation == 'Metropolis Image',
              'its points show as Metropolis Image without another click')
        say('seconds from the open volume to the picture (4 clicks, the sampling of %d '
            'points and the first render): %.1f' % (sampler.NumberOfPoints, now - state['opened']))
        compare_with_accumulator(view, sampler, 'after_apply')
        # One legend: the colour map the picture's particles take (Density, by default).
        legends = set(visible_legends(view))
        check(legends == {'VelocityMagnitude'},
              'one legend, the colour map of the array the density comes from: %s' % legends)
        camera = simple.GetActiveCamera()
        state['direction'] = list(np.subtract(camera.GetFocalPoint(), camera.GetPosition()))
        state['points_time'] = sampler.GetClientSideObject().GetOutputDataObject(0).GetMTime()
        display.SMProxy.UpdatePropertyInformation()
        state['accumulations'] = display.SMProxy.GetProperty('NumberOfAccumulations').GetElement(0)
        # The density follows the array's opacity function, the Color Map Editor's.
        check(sampler.FollowColorMapOpacity == 1, 'Follow Color Map Opacity is on')
        opacity = simple.GetOpacityTransferFunction('VelocityMagnitude')
        check(list(sampler.TransferFunction.Points) == list(opacity.Points),
              'the sampler draws from the Color Map Editor\'s opacity function')
        check(list(display.ColorArrayName) == ['POINTS', 'VelocityMagnitude'],
              'the points are coloured by that array (the Color Map Editor edits its map and '
              'opacity with the sampler selected)')
        volume = sm.Fetch(simple.FindSource('tornado48.vti'))
        low, high = volume.GetPointData().GetArray('VelocityMagnitude').GetRange()
        xs = list(sampler.TransferFunction.Points)[0::4]
        check(abs(xs[0] - low) <= 1e-6 * high and abs(xs[-1] - high) <= 1e-6 * high,
              'its opacity function (new) spans the volume\'s range %.4g-%.4g: %s'
              % (low, high, xs))
        builtins.metropolis_runs = [0]
        sampler.GetClientSideObject().AddObserver(
            vtkCommand.StartEvent, lambda *a: builtins.metropolis_runs.__setitem__(
                0, builtins.metropolis_runs[0] + 1))
        state['checked'] = time.time()
    elif state['stage'] == 2:
        sampler = sampler_of(view)
        camera = simple.GetActiveCamera()
        direction = np.subtract(camera.GetFocalPoint(), camera.GetPosition())
        before = np.array(state['direction'])
        angle = np.degrees(np.arccos(np.dot(direction, before) /
                                     (np.linalg.norm(direction) * np.linalg.norm(before))))
        check(angle > 5.0, 'the drag rotated the camera by %.1f degrees' % angle)
        display = simple.GetDisplayProperties(sampler, view)
        display.SMProxy.UpdatePropertyInformation()
        accumulations = display.SMProxy.GetProperty('NumberOfAccumulations').GetElement(0)
        check(accumulations > state['accumulations'],
              'the picture was formed again for the moving camera (%d images while rotating)'
              % (accumulations - state['accumulations']))
        check(sampler.GetClientSideObject().GetOutputDataObject(0).GetMTime() ==
              state['points_time'], 'the sampler did not run again')
        compare_with_accumulator(view, sampler, 'after_rotation')
        check(builtins.metropolis_runs[0] == 0, 'nothing upstream ran while rotating')
    elif state['stage'] == 3:
        # The Color Map Editor's edit of the opacity curve (what a drag there sets).
        sampler = sampler_of(view)
        opacity = simple.GetOpacityTransferFunction('VelocityMagnitude')
        opacity.Points = FUNNEL
        simple.Render(view)
        simple.Render(view)
        check(builtins.metropolis_runs[0] == 0,
              'editing the opacity function re-samples nothing before Apply')
        check(list(sampler.TransferFunction.Points) != FUNNEL,
              'the sampler still has the function of the last Apply')
        state['edited'] = time.time()
    elif state['stage'] == 4:
        sampler = sampler_of(view)
        check(builtins.metropolis_runs[0] == 1,
              'Apply re-sampled once (%d runs)' % builtins.metropolis_runs[0])
        check(list(sampler.TransferFunction.Points) == FUNNEL,
              'the sampler draws from the edited function')
        say('seconds from the edit to the new picture (Apply, the sampling, the render): %.1f'
            % (now - state['edited']))
        compare_with_accumulator(view, sampler, 'after_edit')
    elif state['stage'] == 5:
        # Filters > Alphabetical > Particle Image Accumulator on the selected sampler, then
        # Apply: no dialog for a second input; the accumulator found the sampler's grid.
        accumulator = simple.GetActiveSource()
        check(accumulator is not None and accumulator.GetXMLName() == 'ParticleImageAccumulator',
              'four more clicks made a Particle Image Accumulator, with no input dialog')
        check(accumulator.Source is None or len(accumulator.Source) == 0,
              'its Source was left empty')
        accumulator.RenderingModel = 'AttenuatedIlluminant'  # the model that needs z_max
        accumulator.UpdatePipeline()
        image = sm.Fetch(accumulator)
        z = image.GetFieldData().GetAbstractArray('ZMaxSource').GetValue(0)
        check(z.startswith('Grid'), 'it took z_max from the sampler\'s grid: %s' % z)
        check(builtins.metropolis_runs[0] == 1,
              'the sampler did not run for it (%d runs since the first Apply)'
              % builtins.metropolis_runs[0])
        # The image shows as the paper's: Intensity in grey over [0, I_max], its legend.
        shown = simple.GetDisplayProperties(accumulator, view)
        check(list(shown.ColorArrayName) == ['POINTS', 'Intensity'], 'the image shows Intensity')
        rgb = list(shown.LookupTable.RGBPoints)
        check(rgb[:4] == [0.0, 0.0, 0.0, 0.0] and rgb[-4:] == [255.0, 1.0, 1.0, 1.0],
              'in grey from 0 to I_max = 255: %s ... %s' % (rgb[:4], rgb[-4:]))
        check(visible_legends(view, shown.LookupTable) == ['Intensity'],
              'with its legend (Intensity)')
        # For the colour image: the particles take the array's colours (as the macro
        # Metropolis_Use_Array_Color_Map sets); the user picks Illuminant and Apply.
        sampler = sampler_of(view)
        sampler.ColorTransferFunction = simple.GetColorTransferFunction('VelocityMagnitude')
        simple.SetActiveSource(accumulator)
        state['accumulator'] = True
    else:
        accumulator = simple.GetActiveSource()
        check(accumulator.RenderingModel == 'Illuminant', 'the user picked Illuminant')
        shown = simple.GetDisplayProperties(accumulator, view)
        check(list(shown.ColorArrayName) == ['POINTS', 'RGB'] and shown.MapScalars == 0,
              'the colour image shows in its colours (RGB, Map Scalars off) with no step: %s %s'
              % (list(shown.ColorArrayName), shown.MapScalars))
        check(not visible_legends(view, shown.LookupTable), 'and no legend for it')
        say('passed')
    stages.next()
except Exception:  # noqa: BLE001 - everything goes to RESULT_ROUTE
    stages.failed()
