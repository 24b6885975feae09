"""The accumulator from ParaView's Python (run by ctest under pvpython and under pvbatch).

Checks: the documented call ParticleImageAccumulator(Input=sampler,
RenderingModel='AttenuatedIlluminant', AttenuationA=50) works and falls back to z_max from
the points; with Source=OutputPort(sampler, 1) z_max comes from the grid; the image has the
default resolution of the tornado (its x-y point counts), the documented arrays and no NaN;
changing the view re-executes the accumulator and not the sampler; bad input is an error,
not a crash.
"""
import math
import sys

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm

LoadPlugin(sys.argv[1], remote=False, ns=globals())

N = 60000
source = TornadoSource(Dimensions=[48, 40, 32])
function = CreatePiecewiseFunction(Points=[0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0,
                                           0.32, 1.0, 0.5, 0.0])
sampler = MetropolisPointSampler(Input=source, Scalars=['POINTS', 'VelocityMagnitude'],
                                 TransferFunction=function, NumberOfPoints=N, Seed=5)
for name in ['RenderingModel', 'AttenuationA', 'MaximumIntensity', 'ViewDirection', 'ViewUp',
             'Resolution', 'Source']:
    assert name in ParticleImageAccumulator(Input=sampler).ListProperties(), name

# The call as the documentation writes it: no Source; the accumulator finds the
# sampler's grid for z_max itself, unless told not to (then z_max from the points).
found = ParticleImageAccumulator(Input=sampler, RenderingModel='AttenuatedIlluminant',
                                 AttenuationA=50)
found.UpdatePipeline()
assert sm.Fetch(found).GetFieldData().GetAbstractArray('ZMaxSource').GetValue(0) == \
    'Grid (image columns)', sm.Fetch(found).GetFieldData().GetAbstractArray('ZMaxSource').GetValue(0)
plain = ParticleImageAccumulator(Input=sampler, RenderingModel='AttenuatedIlluminant',
                                 AttenuationA=50, UseSamplerDensityField=0)
plain.UpdatePipeline()
image = sm.Fetch(plain)
assert image.GetExtent() == (0, 47, 0, 39, 0, 0), image.GetExtent()
assert image.GetFieldData().GetAbstractArray('ZMaxSource').GetValue(0) == 'Points'
for name in ['Intensity', 'Estimate', 'WeightSum', 'WeightedDensitySum', 'ZMax']:
    assert image.GetPointData().GetArray(name) is not None, name
assert image.GetPointData().GetArray('Count') is None, 'only the sums the model needs'
intensity = image.GetPointData().GetArray('Intensity')
values = [intensity.GetValue(i) for i in range(intensity.GetNumberOfTuples())]
assert all(not math.isnan(v) and 0.0 <= v <= 255.0 for v in values)
assert max(values) == 255.0

# With the sampler's density field, z_max comes from the grid.
sampler_object = sampler.GetClientSideObject()
points_time = sampler_object.GetOutputDataObject(0).GetMTime()
grid = ParticleImageAccumulator(Input=OutputPort(sampler, 0), Source=OutputPort(sampler, 1),
                                RenderingModel='AttenuatedIlluminant', AttenuationA=50)
grid.UpdatePipeline()
image = sm.Fetch(grid)
assert image.GetFieldData().GetAbstractArray('ZMaxSource').GetValue(0).startswith('Grid')
assert sampler_object.GetOutputDataObject(0).GetMTime() == points_time, 'no resampling'

# X-ray counts sum to N; changing the view, model or resolution does not resample.
xray = ParticleImageAccumulator(Input=sampler, RenderingModel='XRay')
xray.UpdatePipeline()
count = sm.Fetch(xray).GetPointData().GetArray('Count')
assert sum(count.GetValue(i) for i in range(count.GetNumberOfTuples())) == N
xray.ViewDirection = [1, 0, 0]
xray.ViewUp = [0, 0, 1]
xray.UpdatePipeline()
assert sm.Fetch(xray).GetExtent() == (0, 39, 0, 31, 0, 0), 'y-z point counts'
xray.Resolution = [64, 20]
xray.RenderingModel = 'Illuminant'
xray.UpdatePipeline()
assert sm.Fetch(xray).GetExtent() == (0, 63, 0, 19, 0, 0)
assert sampler_object.GetOutputDataObject(0).GetMTime() == points_time, 'no resampling'

# Colour: the array's colour map gives each particle a colour; the illuminant models
# average it into an RGB image; editing the colour map re-samples the colours.
lut = GetColorTransferFunction('VelocityMagnitude')
lut.ApplyPreset('Jet', True)
lut.RescaleTransferFunction(0.2, 0.32)
coloured = MetropolisPointSampler(Input=source, Scalars=['POINTS', 'VelocityMagnitude'],
                                  TransferFunction=function, ColorTransferFunction=lut,
                                  NumberOfPoints=N, Seed=5)
cloud = sm.Fetch(coloured)
colours = cloud.GetPointData().GetArray('Colors')
assert colours is not None and colours.GetNumberOfComponents() == 3
rgb_image = ParticleImageAccumulator(Input=coloured, RenderingModel='Illuminant')
rgb_image.UpdatePipeline()
rgb = sm.Fetch(rgb_image).GetPointData().GetArray('RGB')
assert rgb is not None and rgb.GetNumberOfComponents() == 3
tuples = [rgb.GetTuple3(i) for i in range(rgb.GetNumberOfTuples())]
assert sum(1 for r, g, b in tuples if max(r, g, b) - min(r, g, b) > 40) > 0.05 * len(tuples), \
    'a colour image, not grey'
before = colours.GetTuple3(0)
lut.ApplyPreset('Grayscale', True)
lut.RescaleTransferFunction(0.2, 0.32)
grey = sm.Fetch(coloured).GetPointData().GetArray('Colors')
assert grey.GetTuple3(0)[0] == grey.GetTuple3(0)[1] == grey.GetTuple3(0)[2] and \
    grey.GetTuple3(0) != before, 'editing the colour map re-colours the points'

# Streaming through ParaView's proxies (a post filter sits between the two filters): the
# image in 5 passes equals the one-pass image, counts exactly; the attenuated model
# without a grid (two sweeps) too; afterwards the sampler's own output is whole again.
def arrays(proxy, name):
    a = sm.Fetch(proxy).GetPointData().GetArray(name)
    return [a.GetValue(i) for i in range(a.GetNumberOfTuples())]


for model, array, grid_port in (('XRay', 'Count', True), ('Illuminant', 'DensitySum', True),
                                ('AttenuatedIlluminant', 'WeightedDensitySum', False)):
    inputs = dict(Input=OutputPort(coloured, 0))
    if grid_port:
        inputs['Source'] = OutputPort(coloured, 1)
    whole = ParticleImageAccumulator(RenderingModel=model, **inputs)
    streamed = ParticleImageAccumulator(RenderingModel=model, NumberOfPasses=5, **inputs)
    a = arrays(whole, array)
    def set_ups():
        coloured.UpdatePropertyInformation()
        return coloured.GetPropertyValue('NumberOfSetUps')
    before = set_ups()
    b = arrays(streamed, array)
    # ParaView gives the sampler a fresh shallow copy of its input at every pass: the set-up
    # the one-pass image built serves every pass (and both sweeps of the attenuated model
    # without a grid): the number of passes is a chain knob, not the set-up's.
    assert set_ups() - before == 0, \
        'the streamed passes reuse the set-up'

    assert len(a) == len(b) and max(a) > 0, model
    scale = max(abs(v) for v in a)
    assert all(abs(x - y) <= 1e-12 * scale for x, y in zip(a, b)), f'{model}: streamed image differs'
    if array == 'Count':
        assert a == b
    assert sm.Fetch(streamed).GetFieldData().GetArray('NumberOfPoints').GetValue(0) == N
    Delete(streamed)
    Delete(whole)
assert sm.Fetch(coloured).GetNumberOfPoints() == N, 'the whole cloud after streaming'

# Bad input: an error message and an empty image, no crash.
bad = ParticleImageAccumulator(Input=source)  # a grid without a Density array
bad.UpdatePipeline()
assert sm.Fetch(bad).GetNumberOfPoints() == 0
print('pvpython accumulator test passed')
