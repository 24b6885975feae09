"""The preview in the GUI (run from the Python shell by preview.xml): a 330^3 tornado (36M
vertices, above the preview's minimum of 2^25) sampled with 4M points and shown as a
Metropolis Image in its default model (attenuated illuminant particles); one render. The GUI's behaviour has set PreviewPoints (1M) on the new
sampler, so the first execution is a preview: its time, the sampler's state and the frame
drawn (read back without rendering again) are written for preview_check.py."""
import os
import time

from paraview import simple
from vtkmodules.vtkIOImage import vtkPNGWriter
from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter

OUTPUT = os.environ['METROPOLIS_GUI_OUTPUT']
# (METROPOLIS_PREVIEW_SIZE and METROPOLIS_PREVIEW_POINTS change the scene for a measurement:
# Docs/PERFORMANCE.md runs it at 1024^3 with 10M points. METROPOLIS_PREVIEW_POINTS also sets
# the behaviour's PreviewPoints; METROPOLIS_SAMPLER_POINTS, where set, is the sampler's
# NumberOfPoints instead, so that the GUI's 1M preview points of a 10M-point sampler can be
# measured.)
size = int(os.environ.get('METROPOLIS_PREVIEW_SIZE', '330'))
tornado = simple.TornadoSource(Dimensions=[size, size, size], GenerateVelocity=0)
simple.RenameSource('BigTornado', tornado)
tornado.UpdatePipeline()
opacity = simple.CreatePiecewiseFunction(Points=[0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0,
                                                 0.32, 1.0, 0.5, 0.0])
sampler = simple.MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                        TransferFunction=opacity, FollowColorMapOpacity=0,
                                        NumberOfPoints=int(os.environ.get('METROPOLIS_SAMPLER_POINTS', os.environ.get('METROPOLIS_PREVIEW_POINTS', '4000000'))))
simple.RenameSource('PreviewSampler', sampler)
# As Apply does: the sampler shown (its pipeline updated: the preview), then one render.
view = simple.GetActiveViewOrCreate('RenderView')
simple.Hide(tornado, view)
view.ViewSize = [400, 400]
view.OrientationAxesVisibility = 0
view.CameraPosition = [0, 0, 60]
view.CameraFocalPoint = [0, 0, 0]
view.CameraViewUp = [0, 1, 0]
start = time.time()
display = simple.Show(sampler, view)
updated = time.time() - start
# The preview's figures from the data information gathered by that update (a fetch now would
# see the sampler modified once the view has drawn the preview).
information = sampler.GetDataInformation().DataInformation.GetFieldDataInformation()
mass = information.GetArrayInformation('TotalMass').GetComponentRange(0)[0]
standard = information.GetArrayInformation('TotalMassStandardError')
error = standard.GetComponentRange(0)[0] if standard else -1.0
representation = display.SMProxy.GetProperty('Representation').GetElement(0)
model = display.SMProxy.GetProperty('ImageRenderingModel').GetElement(0)  # the default: what a user sees
simple.Render(view)
seconds = time.time() - start
proxy = sampler.SMProxy
proxy.UpdatePropertyInformation()
shown = proxy.GetProperty('PreviewShown').GetElement(0)
setups = proxy.GetProperty('NumberOfSetUps').GetElement(0)
asked = proxy.GetProperty('PreviewPoints').GetElement(0)
points = sampler.GetDataInformation().GetNumberOfPoints()
# The frame on the screen now, read back without rendering again (a render would update
# the pipeline: the behaviour has asked for the full run).
grab = vtkWindowToImageFilter()
grab.SetInput(view.GetRenderWindow())
grab.ShouldRerenderOff()
grab.ReadFrontBufferOff()
grab.Update()
writer = vtkPNGWriter()
writer.SetInputConnection(grab.GetOutputPort())
writer.SetFileName(os.path.join(OUTPUT, 'preview_first.png'))
writer.Write()
with open(os.path.join(OUTPUT, 'PREVIEW_FIRST'), 'w') as f:
    f.write('%d %d %d %.3f %.3f %.9g %.9g %d\n' % (asked, shown, setups, updated, seconds, mass,
                                                  error, points))
    f.write('%s (model %d)\n' % (representation, model))
