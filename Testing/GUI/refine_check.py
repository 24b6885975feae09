"""After refine_setup.py and a pause of the player: the GUI rendered the refining picture
again by itself until its last step (4 of 4), from 1 step after the first render."""
import os

from paraview import simple

OUTPUT = os.environ['METROPOLIS_GUI_OUTPUT']
lines = []
try:
    first_step, first_accumulations = map(int, open(os.path.join(OUTPUT, 'REFINE_FIRST')).read().split())
    display = simple.GetDisplayProperties(simple.FindSource('RefiningSampler'),
                                          simple.GetActiveView())
    display.SMProxy.UpdatePropertyInformation()
    step = display.SMProxy.GetProperty('RefinementStep').GetElement(0)
    accumulations = display.SMProxy.GetProperty('NumberOfAccumulations').GetElement(0)
    lines.append('after the first render: step %d (%d accumulations)' % (first_step, first_accumulations))
    lines.append('after the pause: step %d (%d accumulations)' % (step, accumulations))
    ok = first_step == 1 and step == 4 and accumulations - first_accumulations == 3
    lines.append('passed' if ok else 'FAILED: the GUI did not refine to 4 steps by itself')
except Exception as error:  # noqa: BLE001 (reported in the result)
    lines.append('FAILED: %r' % (error,))
with open(os.path.join(OUTPUT, 'RESULT_REFINE'), 'w') as f:
    f.write('\n'.join(lines) + '\n')
