"""The state test's checks, run by the GUI's Python shell (Run Script, played by
state_save.xml and state_load.xml) four times, over two ParaView sessions: after the
sampler's first Apply (it follows the Color Map Editor's opacity); in a fresh ParaView,
after File > Load State (the link came back: Follow Color Map Opacity on, the sampler's
curve the editor's); to edit the array's opacity curve as the Color Map Editor does
(nothing runs; the test player then checks that Apply turned on); after the user's Apply
(the sampler ran once, with the edited curve: its points lie where the new curve is not
zero). Writes RESULT_STATE into the output folder (the last line says 'passed' after the
fourth run); any failure is written there too.
"""
import builtins
import os
import sys

import numpy as np
from paraview import servermanager as sm
from paraview import simple
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkCommand

sys.path.insert(0, os.environ['METROPOLIS_GUI_SCRIPTS'])
from gui_stages import OUTPUT, Stages  # noqa: E402

ARRAY = 'VelocityMagnitude'
# The edit: density only for VelocityMagnitude between 0.2 and 0.5 (a tent at 0.32).
FUNNEL = [0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0]
stages = Stages('STATE')
state, say, check = stages.state, stages.say, stages.check


def sampler_of():
    for proxy in simple.GetSources().values():
        if proxy.GetXMLName() == 'MetropolisPointSampler':
            return proxy
    return None


def inside_share(sampler):
    """The share of the sampler's points whose VelocityMagnitude lies where FUNNEL is
    not zero."""
    points = sm.Fetch(sampler)
    values = vtk_to_numpy(points.GetPointData().GetArray(ARRAY))
    return float(np.mean((values > FUNNEL[4]) & (values < FUNNEL[8]))), len(values)


def follows(sampler, text):
    check(sampler.FollowColorMapOpacity == 1, '%s: Follow Color Map Opacity is on' % text)
    opacity = simple.GetOpacityTransferFunction(ARRAY)
    check(sampler.TransferFunction is not None and
          list(sampler.TransferFunction.Points) == list(opacity.Points),
          '%s: the sampler draws from the Color Map Editor\'s curve' % text)


try:
    sampler = sampler_of()
    if state['stage'] == 0:
        check(sampler is not None, 'the clicks made a Metropolis Point Sampler')
        follows(sampler, 'after the first Apply')
        share, count = inside_share(sampler)
        state['share'] = share
        say('%d points; %.3f of them where the edit will keep density' % (count, share))
    elif state['stage'] == 1:
        check(sampler is not None, 'Load State brought back the Metropolis Point Sampler')
        follows(sampler, 'after Load State')
        share, count = inside_share(sampler)
        check(abs(share - state['share']) < 1e-12,
              'the loaded sampler drew the points it drew before saving (%.3f)' % share)
        builtins.metropolis_state_runs = [0]
        sampler.GetClientSideObject().AddObserver(
            vtkCommand.StartEvent, lambda *a: builtins.metropolis_state_runs.__setitem__(
                0, builtins.metropolis_state_runs[0] + 1))
    elif state['stage'] == 2:
        # The Color Map Editor's edit of the opacity curve (what a drag there sets).
        opacity = simple.GetOpacityTransferFunction(ARRAY)
        opacity.Points = FUNNEL
        view = simple.GetActiveView()
        simple.Render(view)
        simple.Render(view)
        check(builtins.metropolis_state_runs[0] == 0,
              'editing the opacity curve re-samples nothing before Apply')
        check(list(sampler.TransferFunction.Points) != FUNNEL,
              'the sampler still has the curve of the last Apply')
    else:
        check(builtins.metropolis_state_runs[0] == 1,
              'Apply re-sampled once (%d runs)' % builtins.metropolis_state_runs[0])
        check(list(sampler.TransferFunction.Points) == FUNNEL,
              'the sampler draws from the edited curve')
        share, count = inside_share(sampler)
        check(share > 0.95 and share > state['share'] + 0.2,
              'after Apply %.3f of the %d points lie where the edited curve is not zero '
              '(%.3f before the edit)' % (share, count, state['share']))
        say('passed')
    stages.next()
except Exception:  # noqa: BLE001 - everything goes to RESULT_STATE
    stages.failed()
