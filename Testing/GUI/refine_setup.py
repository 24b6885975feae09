"""Views that refine, in the GUI (run from the Python shell by multiblock.xml): an
EmissionAbsorption Metropolis Image with Refinement Steps 4, rendered once. The player then
pauses (the event loop runs) and refine_check.py checks that the GUI rendered again by
itself until the picture held all 4 steps (pqMetropolisRefinementBehavior)."""
from paraview import simple

tornado = simple.TornadoSource(Dimensions=[32, 32, 32])
opacity = simple.CreatePiecewiseFunction(Points=[0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0,
                                                 0.32, 0.3, 0.5, 0.0])
sampler = simple.MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                        TransferFunction=opacity, FollowColorMapOpacity=0,
                                        TransferFunctionMode='Opacity', NumberOfPoints=400000)
simple.RenameSource('RefiningSampler', sampler)
view = simple.CreateRenderView()
simple.AssignViewToLayout(view)
simple.SetActiveView(view)
display = simple.Show(sampler, view)
display.SetRepresentationType('Metropolis Image')
display.ImageRenderingModel = 'EmissionAbsorption'
display.RefinementSteps = 4
simple.Render(view)
display.SMProxy.UpdatePropertyInformation()
with open(__import__('os').path.join(__import__('os').environ['METROPOLIS_GUI_OUTPUT'],
                                     'REFINE_FIRST'), 'w') as f:
    f.write('%d %d\n' % (display.SMProxy.GetProperty('RefinementStep').GetElement(0),
                         display.SMProxy.GetProperty('NumberOfAccumulations').GetElement(0)))
