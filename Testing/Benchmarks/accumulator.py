"""What each rendering model costs on the default scene, side by side in one run.

The tornado (D^3, default transfer function), N points sampled once; each accumulator
configuration re-executed three times, the best time kept (the sampler does not re-run).
Ratios are to the X-ray time of the same run.

    pvpython Testing/Benchmarks/accumulator.py --plugin build/.../MetropolisSampling.so
"""
import argparse
import time

from paraview.simple import *  # noqa: F401,F403

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument('--plugin', required=True, help='path of MetropolisSampling.so')
parser.add_argument('--dimension', type=int, default=256)
parser.add_argument('--points', type=int, default=10000000)
args = parser.parse_args()
LoadPlugin(args.plugin, remote=False, ns=globals())

tornado = TornadoSource(Dimensions=[args.dimension] * 3)
funnel = CreatePiecewiseFunction(Points=[0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0,
                                         0.32, 1.0, 0.5, 0.0])
sampler = MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                 TransferFunction=funnel, NumberOfPoints=args.points)
start = time.perf_counter()
sampler.UpdatePipeline()
print(f'tornado {args.dimension}^3, {args.points} points: sampled in '
      f'{time.perf_counter() - start:.2f} s')

points, grid = OutputPort(sampler, 0), OutputPort(sampler, 1)
configurations = [
    ('XRay', dict(Input=points, RenderingModel='XRay')),
    ('Illuminant', dict(Input=points, RenderingModel='Illuminant')),
    ('Attenuated, z_max from the points', dict(Input=points, RenderingModel='AttenuatedIlluminant')),
    ('Attenuated, z_max from the grid (image columns)',
     dict(Input=points, Source=grid, RenderingModel='AttenuatedIlluminant')),
    ('Attenuated, z_max from the grid (cell intersection)',
     dict(Input=points, Source=grid, RenderingModel='AttenuatedIlluminant', UseImageFastPath=0)),
    ('Attenuated, oblique view, z_max from the grid (voxel boxes)',
     dict(Input=points, Source=grid, RenderingModel='AttenuatedIlluminant',
          ViewDirection=[1, 1, -1], ViewUp=[0, 0, 1])),
    ('Attenuated, oblique view, z_max from the grid (cell intersection)',
     dict(Input=points, Source=grid, RenderingModel='AttenuatedIlluminant',
          ViewDirection=[1, 1, -1], ViewUp=[0, 0, 1], UseImageFastPath=0)),
    ('XRay at 1024x1024', dict(Input=points, RenderingModel='XRay', Resolution=[1024, 1024])),
    ('EmissionAbsorption', dict(Input=points, RenderingModel='EmissionAbsorption')),
    ('EmissionAbsorption, 1 thread',
     dict(Input=points, RenderingModel='EmissionAbsorption', NumberOfThreads=1)),
    ('EmissionAbsorption, oblique view',
     dict(Input=points, RenderingModel='EmissionAbsorption', ViewDirection=[1, 1, -1],
          ViewUp=[0, 0, 1])),
    ('EmissionAbsorption at 1024x768',
     dict(Input=points, RenderingModel='EmissionAbsorption', Resolution=[1024, 768])),
    ('EmissionAbsorption at 2048x1536',
     dict(Input=points, RenderingModel='EmissionAbsorption', Resolution=[2048, 1536])),
]
print(f'{"configuration":52} | seconds | ratio to XRay | points/s')
reference = None
for name, properties in configurations:
    accumulator = ParticleImageAccumulator(**properties)
    accumulator.UpdatePipeline()
    vtk_object = accumulator.GetClientSideObject()
    best = float('inf')
    for _ in range(3):
        vtk_object.Modified()
        start = time.perf_counter()
        vtk_object.Update()
        best = min(best, time.perf_counter() - start)
    reference = reference or best
    print(f'{name:52} | {best:7.3f} | {best / reference:13.2f} | {args.points / best:.3g}')
