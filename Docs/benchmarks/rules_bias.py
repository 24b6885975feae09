"""Measure how far the Paper and Exact proposal rules are from the exact distribution.

The tornado (default transfer function) on a D^3 grid: the exact mass of each block of
B^3 voxels (volume times the mean of the corner densities, summed) against the fraction
of points that fall in it, for N points. Reports the total-variation distance
0.5 sum |observed - exact|, the same distance for exact independent draws of the same N
(the noise floor, from the multinomial: E[TV] ~ sum sqrt(p (1-p) / (2 pi N))), the share
of points sitting exactly on grid vertices, acceptance, ESS and seconds.

    pvpython Docs/benchmarks/rules_bias.py --plugin build/.../MetropolisSampling.so
"""
import argparse
import math
import time

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm
from vtk.numpy_interface import dataset_adapter as dsa

parser = argparse.ArgumentParser()
parser.add_argument('--plugin', required=True)
parser.add_argument('--dimension', type=int, default=64)
parser.add_argument('--block', type=int, default=8)
parser.add_argument('--points', type=int, default=2000000)
args = parser.parse_args()
LoadPlugin(args.plugin, remote=False, ns=globals())

D, B, N = args.dimension, args.block, args.points
tornado = TornadoSource(Dimensions=[D] * 3)
funnel = CreatePiecewiseFunction(Points=[0, 0, .5, 0, .2, 0, .5, 0, .32, 1, .5, 0])
image = dsa.WrapDataObject(sm.Fetch(tornado))
m = image.PointData['VelocityMagnitude'].reshape(D, D, D)  # z, y, x
rho = np.clip((m - 0.2) / 0.12, 0.0, 1.0)
corners = sum(rho[a:D - 1 + a, b:D - 1 + b, c:D - 1 + c]
              for a in (0, 1) for b in (0, 1) for c in (0, 1)) / 8.0
G = (D - 1) // B
exact = corners[:G * B, :G * B, :G * B].reshape(G, B, G, B, G, B).sum(axis=(1, 3, 5))
exact_inside = exact.sum()
exact = exact / corners.sum()
floor = sum(math.sqrt(p * (1 - p) / (2 * math.pi * N)) for p in exact.ravel())

print(f'tornado {D}^3, blocks of {B}^3 voxels ({G ** 3} blocks), {N} points')
print(f'noise floor of exact independent draws: TV ~ {floor:.4f}')
print('rules  | TV distance | on vertices | acceptance | ESS      | seconds')
for rules in ['Exact', 'Paper']:
    s = MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                               TransferFunction=funnel, NumberOfPoints=N, ProposalRules=rules,
                               OutputPointsPrecision='Double', GenerateVertices=0)
    t = time.perf_counter()
    s.UpdatePipeline()
    seconds = time.perf_counter() - t
    cloud = dsa.WrapDataObject(sm.Fetch(s))
    x = np.asarray(cloud.Points)
    index = np.minimum((x // B).astype(int), G)
    keep = (index < G).all(axis=1)
    counts = np.zeros((G, G, G))
    np.add.at(counts, (index[keep, 2], index[keep, 1], index[keep, 0]), 1.0)
    tv = 0.5 * np.abs(counts / N - exact).sum()
    on_vertex = np.mean((x == np.floor(x)).all(axis=1))
    fd = cloud.FieldData
    print(f'{rules:6} | {tv:11.4f} | {on_vertex:11.4f} | {fd["AcceptanceRate"][0]:10.3f} | '
          f'{fd["EffectiveSampleSize"][0]:8.0f} | {seconds:.2f}')
    Delete(s)
