"""The display-panel test's checks, run by the GUI's Python shell (Run Script, played by
panel.xml) three times: after the sampler's first Apply (a Metropolis Image in the
AttenuatedIlluminant model, coloured, with its legend); after the user picked XRay in the
Display section (a grey picture: no colour legend); after AttenuatedIlluminant again (the
legend is back). Writes RESULT_PANEL into the output folder (the last line says 'passed'
after the third run); any failure is written there too.
"""
import os
import sys

from paraview import simple

sys.path.insert(0, os.environ['METROPOLIS_GUI_SCRIPTS'])
from gui_stages import OUTPUT, Stages  # noqa: E402

ARRAY = 'VelocityMagnitude'
stages = Stages('PANEL')
state, say, check = stages.state, stages.say, stages.check


def legends(view):
    """The titles of the colour legends shown in the view, found without making any."""
    return sorted(bar.Title for bar in view.Representations
                  if bar.GetXMLName() == 'ScalarBarWidgetRepresentation' and bar.Visibility)


def sampler_of():
    for proxy in simple.GetSources().values():
        if proxy.GetXMLName() == 'MetropolisPointSampler':
            return proxy
    return None


try:
    view = simple.GetActiveView()
    sampler = sampler_of()
    display = simple.GetDisplayProperties(sampler, view)
    simple.SaveScreenshot(os.path.join(OUTPUT, 'panel_%d.png' % state['stage']), view,
                          ImageResolution=[400, 300])
    if state['stage'] == 0:
        check(display.Representation == 'Metropolis Image', 'the points show as Metropolis Image')
        check(display.ImageRenderingModel == 'AttenuatedIlluminant',
              'in the AttenuatedIlluminant model')
        check(list(display.ColorArrayName) == ['POINTS', ARRAY], 'coloured by %s' % ARRAY)
        check(legends(view) == [ARRAY], 'with the legend of its colour map: %s' % legends(view))
    elif state['stage'] == 1:
        check(display.ImageRenderingModel == 'XRay', 'the user picked XRay in the Display section')
        check(list(display.ColorArrayName) == ['POINTS', ARRAY], 'still coloured by %s' % ARRAY)
        check(legends(view) == [], 'the grey X-ray picture shows no colour legend: %s'
              % legends(view))
    else:
        check(display.ImageRenderingModel == 'AttenuatedIlluminant',
              'the user picked AttenuatedIlluminant again')
        check(legends(view) == [ARRAY], 'the coloured picture has its legend again: %s'
              % legends(view))
        say('passed')
    stages.next()
except Exception:  # noqa: BLE001 - everything goes to RESULT_PANEL
    stages.failed()
