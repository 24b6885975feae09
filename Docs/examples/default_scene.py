"""The main job: sample the built-in default scene and write the point cloud.

The scene is the paper's tornado (Crawfis's procedural field on 256^3 points, Table 1)
with a transfer function that keeps its funnel: density 0 below a velocity magnitude of
0.2, rising linearly to 1 at 0.32. Ten million points, as in the paper.

    pvpython Docs/examples/default_scene.py --plugin build/.../MetropolisSampling.so
"""
import argparse
import os
import time

from paraview.simple import *  # noqa: F401,F403

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument('--plugin', required=True, help='path of MetropolisSampling.so')
parser.add_argument('--dimension', type=int, default=256, help='grid points per axis')
parser.add_argument('--points', type=int, default=10000000, help='number of points')
parser.add_argument('--seed', type=int, default=0)
parser.add_argument('--threads', type=int, default=0, help='0: all cores')
parser.add_argument('--output', default='output', help='folder for the results')
args = parser.parse_args()

LoadPlugin(args.plugin, remote=False, ns=globals())
os.makedirs(args.output, exist_ok=True)

tornado = TornadoSource(Dimensions=[args.dimension] * 3)
start = time.perf_counter()
tornado.UpdatePipeline()
generated = time.perf_counter() - start

funnel = CreatePiecewiseFunction(Points=[0.0, 0.0, 0.5, 0.0,
                                         0.2, 0.0, 0.5, 0.0,
                                         0.32, 1.0, 0.5, 0.0])
sampler = MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                 TransferFunction=funnel, NumberOfPoints=args.points,
                                 Seed=args.seed, NumberOfThreads=args.threads)
start = time.perf_counter()
sampler.UpdatePipeline()
seconds = time.perf_counter() - start


def field(name):
    return sampler.FieldData[name].GetRange()[0]


cloud = os.path.join(args.output, 'tornado_points.vtp')
# Inline binary: files with an appended section do not read back with Debian 12's
# patched expat (2.5.0+deb12u5).
SaveData(cloud, proxy=sampler, DataMode='Binary')

points = sampler.GetDataInformation().GetNumberOfPoints()
print(f'scene          tornado {args.dimension}^3 (generated in {generated:.2f} s)')
print(f'points         {points}')
print(f'seconds        {seconds:.2f} (sampling, {os.cpu_count()} cores)')
print(f'points/second  {points / seconds:.3g}')
print(f'acceptance     {field("AcceptanceRate"):.3f}')
print(f'effective n    {field("EffectiveSampleSize"):.4g} (batch means)')
print(f'total mass     {field("TotalMass"):.6g}')
print(f'point cloud    {cloud}')
print('paper, Table 1 tornado 256^3, 10M points: 7.8 s for sampling plus X-ray rendering '
      'on one 3.0 GHz Xeon core (1.3 M points/s)')
