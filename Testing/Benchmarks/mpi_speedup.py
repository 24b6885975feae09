"""Speed-up from 1 to P ranks (run this under mpirun -np P; compare the figures of runs with
different P on the same machine, back to back).

Tornado D^3, N points, the attenuated model with z_max from the grid: each repetition
changes the seed, so the sampler and the accumulator re-execute on every rank; the best of
--repeats is printed (rank 0's wall clock, which waits for the reductions).

    OMP_NUM_THREADS=1 mpirun -np 2 pvbatch Testing/Benchmarks/mpi_speedup.py --plugin <so>
"""
import argparse
import time

from paraview.simple import *  # noqa: F401,F403
from paraview.modules.vtkRemotingCore import vtkProcessModule

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument('--plugin', required=True)
parser.add_argument('--dimension', type=int, default=256)
parser.add_argument('--points', type=int, default=10000000)
parser.add_argument('--repeats', type=int, default=4)
args = parser.parse_args()
LoadPlugin(args.plugin, remote=False, ns=globals())
ranks = vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()

tornado = TornadoSource(Dimensions=[args.dimension] * 3)
funnel = CreatePiecewiseFunction(Points=[0, 0, .5, 0, .2, 0, .5, 0, .32, 1, .5, 0])
sampler = MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                 TransferFunction=funnel, NumberOfPoints=args.points,
                                 GenerateVertices=0)
image = ParticleImageAccumulator(Input=OutputPort(sampler, 0), Source=OutputPort(sampler, 1),
                                 RenderingModel='AttenuatedIlluminant')
image.UpdatePipeline()
best = float('inf')
for seed in range(1, args.repeats + 1):
    sampler.Seed = seed
    start = time.perf_counter()
    image.UpdatePipeline()
    best = min(best, time.perf_counter() - start)
print(f'{ranks} rank(s): tornado {args.dimension}^3, {args.points} points, sampling + attenuated '
      f'image: best {best:.3f} s of {args.repeats}')
