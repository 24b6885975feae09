"""After preview_setup.py and a pause of the player: the GUI asked for the full run by itself
(the sampler's output is no longer a preview, one set-up, 4M points) and drew it; the preview's
TotalMass lies within 4.5 standard errors of the full run's exact one; and the two pictures agree
within the preview's noise (they draw the same density), both far from an empty picture."""
import os

import numpy
from paraview import servermanager as sm
from paraview import simple
from paraview.vtk.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

OUTPUT = os.environ['METROPOLIS_GUI_OUTPUT']


def grey(path):
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    values = vtk_to_numpy(image.GetPointData().GetScalars()).astype(float)
    return values[:, :3].mean(axis=1)


lines = []
try:
    first_line, representation = open(os.path.join(OUTPUT, 'PREVIEW_FIRST')).read().splitlines()[:2]
    asked, shown, setups, updated, seconds, mass, error, points = first_line.split()
    sampler = simple.FindSource('PreviewSampler')
    view = simple.GetActiveView()
    proxy = sampler.SMProxy
    proxy.UpdatePropertyInformation()
    shown_now = proxy.GetProperty('PreviewShown').GetElement(0)
    setups_now = proxy.GetProperty('NumberOfSetUps').GetElement(0)
    field = sm.Fetch(sampler).GetFieldData()
    exact = field.GetArray('TotalMass').GetValue(0)
    points_now = sampler.GetDataInformation().GetNumberOfPoints()
    simple.SaveScreenshot(os.path.join(OUTPUT, 'preview_refined.png'), view, ImageResolution=[400, 400])
    first, refined = grey(os.path.join(OUTPUT, 'preview_first.png')), grey(os.path.join(OUTPUT, 'preview_refined.png'))
    # 10 x 10-pixel blocks: the preview's 1M points put about 8 in a lit pixel, 800 in a block.
    blocks = lambda v: v.reshape(40, 10, 40, 10).mean(axis=(1, 3))  # noqa: E731
    a, b = blocks(first.reshape(400, 400)), blocks(refined.reshape(400, 400))
    lit = b > b.max() * 0.1
    difference = numpy.abs(a - b)[lit].mean() / b[lit].mean()
    correlation = numpy.corrcoef(a.ravel(), b.ravel())[0, 1]
    different = numpy.abs(first - refined).max()
    lines.append('the behaviour set PreviewPoints %s; the first execution %s s, the first picture %s s '
                 'after it began: preview shown %s, %s set-ups, %s points' % (asked, updated, seconds, shown, setups, points))
    lines.append('shown as %s' % representation)
    lines.append('after the pause: preview shown %d, %d set-ups, %d points' % (shown_now, setups_now, points_now))
    lines.append('TotalMass: preview %s +- %s, full run %.9g' % (mass, error, exact))
    lines.append('pictures in 10x10 blocks: %d lit, mean |preview - full| / mean full %.3f, correlation %.4f; '
                 'largest pixel difference %d levels' % (lit.sum(), difference, correlation, different))
    ok = (representation.startswith('Metropolis Image') and int(asked) == 1000000 and int(shown) == 1 and int(setups) == 0 and int(points) == 1000000 and
          shown_now == 0 and setups_now == 1 and
          points_now == int(os.environ.get('METROPOLIS_SAMPLER_POINTS', os.environ.get('METROPOLIS_PREVIEW_POINTS', '4000000'))) and
          abs(float(mass) - exact) < 4.5 * float(error) and lit.sum() > 200 and
          difference < 0.15 and correlation > 0.95 and different > 0)
    lines.append('passed' if ok else 'FAILED')
except Exception as failure:  # noqa: BLE001 (reported in the result)
    lines.append('FAILED: %r' % (failure,))
with open(os.path.join(OUTPUT, 'RESULT_PREVIEW'), 'w') as f:
    f.write('\n'.join(lines) + '\n')
