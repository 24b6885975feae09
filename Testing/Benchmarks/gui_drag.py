"""Inside the ParaView GUI (paraview --script=gui_drag.py): the scene for gui_drag.sh.

Set up by environment variables (gui_drag.sh sets them):
  GUI_DRAG_OUT     folder for the logs (frames.tsv, ready, timerlog.tsv, setup.txt)
  GUI_DRAG_DATA    the MRI (.vti, array T1)
  GUI_DRAG_MODEL   XRay | Illuminant | AttenuatedIlluminant | Volume
  GUI_DRAG_POINTS  sampler's NumberOfPoints (default 1000000)
  GUI_DRAG_IPOINTS the display's InteractivePoints (default 1000000, the display's own)
  GUI_DRAG_PLUGIN  MetropolisSampling.so, loaded if PV_PLUGIN_PATH did not load it
  GUI_DRAG_SIZE    view size, e.g. 1024x768 (the layout's preview mode locks it)

The script returns at once to the GUI's event loop (the drag comes from xdotool). Every
render of the view's render window is logged to frames.tsv by observers: start and end
(time.time(), the same clock as `date +%s.%N` in the shell), the render window's
DesiredUpdateRate at its start (what the representation tests: > 1 means interactive),
vtkPVRenderView's UsedLODForLastRender, the representation's NumberOfAccumulations and
LastPointsUsed after the render, and whether a mouse interaction was in progress
(interactor Start/EndInteractionEvent). Twice a second (when it grew) ParaView's vtkTimerLog is
dumped to timerlog.tsv (the events that Tools > Timer Log shows).
"""
import os
import time

import paraview.simple as pvs
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkCommonSystem import vtkTimerLog

out = os.environ['GUI_DRAG_OUT']
data = os.environ['GUI_DRAG_DATA']
model = os.environ.get('GUI_DRAG_MODEL', 'AttenuatedIlluminant')
points = int(os.environ.get('GUI_DRAG_POINTS', '1000000'))
ipoints = int(os.environ.get('GUI_DRAG_IPOINTS', '1000000'))
size = [int(v) for v in os.environ.get('GUI_DRAG_SIZE', '1024x768').split('x')]
plugin = os.environ.get('GUI_DRAG_PLUGIN')

log = open(os.path.join(out, 'setup.txt'), 'w')


def note(*args):
    print(*args, file=log, flush=True)


t0 = time.time()
if model != 'Volume' and not hasattr(pvs, 'MetropolisPointSampler'):
    # PV_PLUGIN_PATH did not load it (e.g. caught mid-rebuild): load it by hand; its proxies
    # then appear in this namespace, not in paraview.simple's.
    pvs.LoadPlugin(plugin, remote=False, ns=globals())
    pvs.MetropolisPointSampler = globals()['MetropolisPointSampler']
    note('loaded plugin by LoadPlugin', plugin)

reader = pvs.XMLImageDataReader(registrationName=os.path.basename(data), FileName=[data])
reader.PointArrayStatus = ['T1']
reader.UpdatePipeline()
view = pvs.GetActiveViewOrCreate('RenderView')
layout = pvs.GetLayout(view)
layout.PreviewMode = size  # locks the view at this size in the GUI

if model == 'Volume':
    display = pvs.Show(reader, view)
    display.SetRepresentationType('Volume')
    pvs.ColorBy(display, ('POINTS', 'T1'))
    display.RescaleTransferFunctionToDataRange(True, False)
    metropolis = None
else:
    sampler = pvs.MetropolisPointSampler(registrationName='MetropolisPointSampler1',
                                         Input=reader)
    sampler.Scalars = ['POINTS', 'T1']
    sampler.NumberOfPoints = points
    t = time.time()
    sampler.UpdatePipeline()
    note('sampling %.3f s' % (time.time() - t))
    display = pvs.Show(sampler, view)
    if display.Representation != 'Metropolis Image':
        display.SetRepresentationType('Metropolis Image')
    pvs.ColorBy(display, ('POINTS', 'T1'))
    display.ImageRenderingModel = model
    display.InteractivePoints = ipoints
    metropolis = display  # the exposed information properties of its subproxy
    pvs.SetActiveSource(sampler)
pvs.ResetCamera(view)
view.Update()

renwin = view.GetRenderWindow()
iren = view.GetInteractor()
pvview = view.GetClientSideObject()
state = {'interacting': 0, 'start': 0.0, 'rate': 0.0, 'n': 0, 'still': 0}
frames = open(os.path.join(out, 'frames.tsv'), 'w')
print('start\tend\tdesired_update_rate\tused_lod\tinteracting\taccumulations\tpoints_used'
      '\twidth\theight',
      file=frames, flush=True)


def rep_info():
    if metropolis is None:
        return -1, -1
    metropolis.SMProxy.UpdatePropertyInformation()
    return (metropolis.SMProxy.GetProperty('NumberOfAccumulations').GetElement(0),
            metropolis.SMProxy.GetProperty('LastPointsUsed').GetElement(0))


def on_start(obj, event):
    state['start'] = time.time()
    state['rate'] = obj.GetDesiredUpdateRate()


def on_end(obj, event):
    end = time.time()
    acc, used = rep_info()
    print('%.4f\t%.4f\t%g\t%d\t%d\t%d\t%d\t%d\t%d'
          % ((state['start'], end, state['rate'], pvview.GetUsedLODForLastRender(),
              state['interacting'], acc, used) + tuple(obj.GetSize())),
          file=frames, flush=True)


def dump_timer_log():
    # Every event (what Tools > Timer Log lists): index, type (0 standalone, 1 start,
    # 2 end, 3 inserted), wall time since the log began, text.
    with open(os.path.join(out, 'timerlog.tsv'), 'w') as f:
        for i in range(vtkTimerLog.GetNumberOfEvents()):
            print('%d\t%d\t%.6f\t%s' % (i, vtkTimerLog.GetEventType(i),
                                        vtkTimerLog.GetEventWallTime(i),
                                        vtkTimerLog.GetEventString(i)), file=f)


def on_interaction(flag):
    def callback(obj, event):
        state['interacting'] = flag
        print('#%s\t%.4f' % (event, time.time()), file=frames, flush=True)
    return callback


renwin.AddObserver(vtkCommand.StartEvent, on_start)
renwin.AddObserver(vtkCommand.EndEvent, on_end)
iren.AddObserver(vtkCommand.StartInteractionEvent, on_interaction(1))
iren.AddObserver(vtkCommand.EndInteractionEvent, on_interaction(0))


def on_timer(obj, event):
    # The timer log, whenever it grew, twice a second (QVTKInteractor's Qt timers): a dump
    # from inside a render would miss that render's own end.
    n = vtkTimerLog.GetNumberOfEvents()
    if n != state['n']:
        state['n'] = n
        dump_timer_log()


iren.AddObserver(vtkCommand.TimerEvent, on_timer)
iren.CreateRepeatingTimer(500)

vtkTimerLog.SetLogging(1)
vtkTimerLog.SetMaxEntries(1000000)  # VTK's default of 100 wraps within a drag
vtkTimerLog.ResetLog()
pvs.Render(view)
note('model %s, points %d, InteractivePoints %d, view size %s, render window size %s, '
     'setup %.2f s' % (model, points, ipoints, list(view.ViewSize), renwin.GetSize(),
                       time.time() - t0))
note('interactor %s, render window %s, view %s' % (iren.GetClassName(), renwin.GetClassName(),
                                                   pvview.GetClassName()))
note('LODThreshold %s, LODResolution %s, NonInteractiveRenderDelay %s'
     % (view.LODThreshold, view.LODResolution, view.NonInteractiveRenderDelay))
open(os.path.join(out, 'ready'), 'w').write('%.4f\n' % time.time())
