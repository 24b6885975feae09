"""Statistical inefficiency of the chains on the default scene, and how the knobs move it.

tau = (error of the Metropolis image / error of the exact independent sampler's image)^2
at the same number of points: the factor of extra points the chains need for the same
picture. Error: RMS relative error of the X-ray image (pixels = voxel columns, looking
down z) against its exact limit (each voxel's mass is its volume times the mean of its
corner densities), over the columns holding at least a quarter of the mean mass; two
seeds pooled. Seconds are sampling only; "cost" = tau x seconds, the time to reach the
independent sampler's error at this N.

    pvpython Testing/Benchmarks/tau.py --plugin build/.../MetropolisSampling.so
"""
import time

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm
from vtk.numpy_interface import dataset_adapter as dsa

import tornado_blocks
from tornado_blocks import FUNNEL, parse

args = parse(128, 16, 1000000, __doc__.splitlines()[0])
# parse() loaded the plugin into tornado_blocks' namespace.
TornadoSource = tornado_blocks.TornadoSource
MetropolisPointSampler = tornado_blocks.MetropolisPointSampler
ParticleImageAccumulator = tornado_blocks.ParticleImageAccumulator
D = args.dimension
tornado = TornadoSource(Dimensions=[D] * 3)
m = dsa.WrapDataObject(sm.Fetch(tornado)).PointData['VelocityMagnitude']
rho = np.clip((np.asarray(m).reshape(D, D, D) - 0.2) / 0.12, 0.0, 1.0)  # z, y, x
corners = sum(rho[a:D - 1 + a, b:D - 1 + b, c:D - 1 + c]
              for a in (0, 1) for b in (0, 1) for c in (0, 1)) / 8.0
exact = corners.sum(axis=0)  # y, x: column mass per unit area (unit voxels)
keep = exact >= 0.25 * exact.mean()
funnel = CreatePiecewiseFunction(Points=FUNNEL)


def error(seed, **properties):
    sampler = MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                     TransferFunction=funnel, NumberOfPoints=args.points,
                                     GenerateVertices=0, Seed=seed, **properties)
    start = time.perf_counter()
    sampler.UpdatePipeline()
    seconds = time.perf_counter() - start
    image = ParticleImageAccumulator(Input=sampler, RenderingModel='XRay', Resolution=[D - 1, D - 1])
    estimate = np.asarray(dsa.WrapDataObject(sm.Fetch(image)).PointData['Estimate']).reshape(D - 1, D - 1)
    Delete(image)
    Delete(sampler)
    relative = (estimate[keep] - exact[keep]) / exact[keep]
    return float(np.mean(relative ** 2)), seconds


def measure(**properties):
    squared, seconds = zip(*(error(seed, **properties) for seed in (1, 2)))
    return np.mean(squared), np.mean(seconds)


reference, reference_seconds = measure(SamplingMethod='Independent')
print(f'tornado {D}^3, {args.points} points, {keep.sum()} columns; independent sampler: '
      f'RMS error {np.sqrt(reference):.4f}, {reference_seconds:.2f} s')
print(f'{"setting":24} | RMS error | tau   | seconds | cost (tau x s)')
settings = [('defaults', {})]
settings += [(f'StepLength {v}', {'StepLength': v}) for v in (2.5, 10.0, 20.0)]
settings += [(f'JumpInterval {v}', {'JumpInterval': v}) for v in (0, 2, 5, 10, 100)]
settings += [(f'NumberOfChains {v}', {'NumberOfChains': v}) for v in (4, 64, 256)]
settings += [('BurnIn 1000', {'BurnIn': 1000}), ('ProposalRules Paper', {'ProposalRules': 'Paper'})]
settings += [('StepLength 2.5, Jump 2', {'StepLength': 2.5, 'JumpInterval': 2}),
             ('StepLength 1.5, Jump 2', {'StepLength': 1.5, 'JumpInterval': 2}),
             ('StepLength 2.5, Jump 5', {'StepLength': 2.5, 'JumpInterval': 5})]
for name, properties in settings:
    squared, seconds = measure(**properties)
    tau = squared / reference
    print(f'{name:24} | {np.sqrt(squared):9.4f} | {tau:5.2f} | {seconds:7.2f} | {tau * seconds:6.2f}',
          flush=True)
