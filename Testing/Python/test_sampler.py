"""The sampler from ParaView's Python (run by ctest under pvpython and under pvbatch).

Checks: the plugin loads; the proxy has the documented properties; a transfer function
from CreatePiecewiseFunction and one from GetOpacityTransferFunction give the same points
(same function, same seed); editing the opacity function re-executes the sampler;
enumerations take their names; the output carries its arrays and field data; in a render
view, each execution writes into the memory of the output two before it.
"""
import sys

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm

LoadPlugin(sys.argv[1], remote=False, ns=globals())

CORE = [0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0]
N = 40000

source = TornadoSource(Dimensions=[40, 40, 40])
function = CreatePiecewiseFunction(Points=CORE)
sampler = MetropolisPointSampler(Input=source, Scalars=['POINTS', 'VelocityMagnitude'],
                                 TransferFunction=function, NumberOfPoints=N, Seed=3)
for name in ['Scalars', 'TransferFunction', 'NumberOfPoints', 'StepLength', 'JumpInterval',
             'BurnIn', 'Seed', 'NumberOfChains', 'NumberOfThreads', 'ProposalRules',
             'Classification']:
    assert name in sampler.ListProperties(), name
sampler.UpdatePipeline()
first = sm.Fetch(sampler)
assert first.GetNumberOfPoints() == N, first.GetNumberOfPoints()
assert first.GetNumberOfVerts() == N
density = first.GetPointData().GetArray('Density')
assert density is not None and density.GetRange()[0] > 0.0, 'every point has positive density'
assert first.GetPointData().GetArray('VelocityMagnitude') is not None
field = first.GetFieldData()
for name in ['TotalMass', 'SourceBounds', 'AcceptanceRate', 'EffectiveSampleSize',
             'NumberOfChains', 'Seed']:
    assert field.GetArray(name) is not None, name
assert field.GetArray('TotalMass').GetValue(0) > 0.0
assert [field.GetArray('SourceBounds').GetValue(i) for i in range(6)] == [0, 39, 0, 39, 0, 39]
# The default, Automatic, draws independently here, each cell by its exact mass and a point
# from rho itself: nothing is rejected. The chains reject some of their steps.
method = first.GetFieldData().GetAbstractArray('SamplingMethod').GetValue(0)
acceptance = field.GetArray('AcceptanceRate').GetValue(0)
assert method in ('Independent', 'Metropolis'), method
assert (acceptance == 1.0) if method == 'Independent' else (0.0 < acceptance < 1.0), (method, acceptance)

# The Color Map Editor's opacity function of the array drives the sampler too.
opacity = GetOpacityTransferFunction('VelocityMagnitude')
opacity.Points = CORE
linked = MetropolisPointSampler(Input=source, Scalars=['POINTS', 'VelocityMagnitude'],
                                TransferFunction=opacity, NumberOfPoints=N, Seed=3)
linked.UpdatePipeline()
second = sm.Fetch(linked)
a, b = first.GetPoints().GetData(), second.GetPoints().GetData()
assert all(a.GetTuple3(i) == b.GetTuple3(i) for i in range(0, N, 7)), 'same function, same seed'
mass = second.GetFieldData().GetArray('TotalMass').GetValue(0)

# Editing the opacity function re-executes: only the funnel's very top now has density.
opacity.Points = [0.0, 0.0, 0.5, 0.0, 0.27, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0]
linked.UpdatePipeline()
third = sm.Fetch(linked)
assert third.GetFieldData().GetArray('TotalMass').GetValue(0) < mass, 'edit took effect'
magnitude = third.GetPointData().GetArray('VelocityMagnitude')
assert magnitude.GetRange()[1] > 0.27

# Enumerations by name, and the other classification.
sampler.ProposalRules = 'Paper'
sampler.Classification = 'PostClassification'
sampler.UpdatePipeline()
assert sm.Fetch(sampler).GetNumberOfPoints() == N


# Issue 28: in a render view, ParaView's post filter and the representation hold each output
# until the next replaces it, so every execution needs new point arrays; once the older
# output is let go, its memory goes to the next execution (no fresh pages to zero). Read
# from the sampler's PrintSelf (the plugin's class is not wrapped into Python).
def diagnostic(proxy, name):
    for line in str(proxy.GetClientSideObject()).splitlines():
        if line.strip().startswith(name + ':'):
            return int(line.split(':')[1])
    raise AssertionError(name + ' not printed')


shown = MetropolisPointSampler(Input=source, Scalars=['POINTS', 'VelocityMagnitude'],
                               TransferFunction=function, NumberOfPoints=600000, Seed=3)
view = CreateRenderView()
Show(shown, view)
Render(view)
for seed in range(4, 8):
    shown.Seed = seed
    Render(view)
    assert sm.Fetch(shown).GetNumberOfPoints() == 600000
# Seed 4's output is new memory (seed 3's still shown); from seed 5 on each takes the three
# arrays of the output two before.
assert diagnostic(shown, 'NumberOfOutputArraysReused') == 0
assert diagnostic(shown, 'NumberOfOutputArraysRecycled') == 9, \
    diagnostic(shown, 'NumberOfOutputArraysRecycled')
print('pvpython sampler test passed')
