# ParaView macro (Macros > Import new macro...): the active Metropolis Point Sampler takes
# the opacity function and colour map of its Scalars array, the ones the Color Map Editor
# edits. Edit them there and press Apply: the points follow.
from paraview.simple import *  # noqa: F401,F403
import metropolis_sampling

sampler = GetActiveSource()
if sampler is None or sampler.GetXMLName() != 'MetropolisPointSampler':
    raise RuntimeError('Select a Metropolis Point Sampler in the Pipeline Browser first.')
opacity, lut = metropolis_sampling.use_array_functions(sampler)
display = GetDisplayProperties(sampler)
ColorBy(display, ('POINTS', sampler.Scalars[1]))
Render()
