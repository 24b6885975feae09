# ParaView macro (Macros > Import new macro...): render what the active 3-D view shows.
# With a Particle Image Accumulator selected, it takes the view's camera direction, up and
# size in pixels; with a Metropolis Point Sampler selected, an attenuated-illuminant
# accumulator is created on it first.
from paraview.simple import *  # noqa: F401,F403
import metropolis_sampling

view = GetActiveView()
source = GetActiveSource()
if source is None:
    raise RuntimeError('Select a sampler or an accumulator in the Pipeline Browser first.')
if source.GetXMLName() == 'MetropolisPointSampler':
    source = metropolis_sampling.accumulator(source, RenderingModel='AttenuatedIlluminant')
elif source.GetXMLName() != 'ParticleImageAccumulator':
    raise RuntimeError('Select a Metropolis Point Sampler or a Particle Image Accumulator.')
metropolis_sampling.image_from_camera(source, view)
source.UpdatePipeline()
