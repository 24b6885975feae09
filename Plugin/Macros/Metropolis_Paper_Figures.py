# ParaView macro (Macros > Import new macro...): the paper's three pictures of the active
# source. With nothing selected, the default scene (the 256^3 tornado, funnel transfer
# function, 10M points); with a volume selected, its active point scalars and their
# opacity function and colour map. One sampler, three accumulators (X-ray, illuminant,
# attenuated with a = 50), shown side by side in the active view, in 2-D.
from paraview.simple import *  # noqa: F401,F403
import metropolis_sampling

source = GetActiveSource()
if source is None:
    source = metropolis_sampling._constructor('TornadoSource')(Dimensions=[256, 256, 256])
    scalars = ['POINTS', 'VelocityMagnitude']
    opacity = GetOpacityTransferFunction('VelocityMagnitude')
    opacity.Points = [0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0]
else:
    # The array the active view colours the source by, else its first point array.
    names = list(source.PointData.keys())
    if not names:
        raise RuntimeError('The active source has no point arrays to sample.')
    coloured = GetDisplayProperties(source).ColorArrayName
    scalars = ['POINTS', coloured[1] if coloured[1] in names else names[0]]
figures = metropolis_sampling.paper_figures(source, scalars)
metropolis_sampling.use_array_functions(figures['sampler'])
view = GetActiveViewOrCreate('RenderView')
for proxy in GetSources().values():
    Hide(proxy, view)
metropolis_sampling.show_figures(figures, view)
Render(view)
