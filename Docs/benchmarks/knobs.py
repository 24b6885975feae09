"""What each chain knob costs and buys, on the default scene.

The tornado (D^3, default transfer function), N points; for each setting: seconds
(sampling only, all cores), acceptance rate and the batch-means effective sample size.
The TV distance to the exact block masses (as in rules_bias.py) shows accuracy.

    pvpython Docs/benchmarks/knobs.py --plugin build/.../MetropolisSampling.so
"""
import argparse
import time

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm
from vtk.numpy_interface import dataset_adapter as dsa

parser = argparse.ArgumentParser()
parser.add_argument('--plugin', required=True)
parser.add_argument('--dimension', type=int, default=128)
parser.add_argument('--block', type=int, default=16)
parser.add_argument('--points', type=int, default=2000000)
args = parser.parse_args()
LoadPlugin(args.plugin, remote=False, ns=globals())
D, B, N = args.dimension, args.block, args.points
tornado = TornadoSource(Dimensions=[D] * 3)
funnel = CreatePiecewiseFunction(Points=[0, 0, .5, 0, .2, 0, .5, 0, .32, 1, .5, 0])
m = dsa.WrapDataObject(sm.Fetch(tornado)).PointData['VelocityMagnitude'].reshape(D, D, D)
rho = np.clip((m - 0.2) / 0.12, 0.0, 1.0)
corners = sum(rho[a:D - 1 + a, b:D - 1 + b, c:D - 1 + c]
              for a in (0, 1) for b in (0, 1) for c in (0, 1)) / 8.0
G = (D - 1) // B
exact = corners[:G * B, :G * B, :G * B].reshape(G, B, G, B, G, B).sum(axis=(1, 3, 5))
exact /= corners.sum()

print(f'tornado {D}^3, {N} points')
print('setting                 | seconds | acceptance | ESS     | TV')
settings = [('defaults', {})]
settings += [(f'StepLength {v}', {'StepLength': v}) for v in (1.0, 2.5, 10.0, 20.0)]
settings += [(f'JumpInterval {v}', {'JumpInterval': v}) for v in (0, 5, 100)]
settings += [(f'NumberOfChains {v}', {'NumberOfChains': v}) for v in (2, 64, 256)]
for name, props in settings:
    s = MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                               TransferFunction=funnel, NumberOfPoints=N, GenerateVertices=0,
                               **props)
    t = time.perf_counter()
    s.UpdatePipeline()
    seconds = time.perf_counter() - t
    cloud = dsa.WrapDataObject(sm.Fetch(s))
    x = np.asarray(cloud.Points)
    index = (x // B).astype(int)
    keep = (index < G).all(axis=1)
    counts = np.zeros((G, G, G))
    np.add.at(counts, (index[keep, 2], index[keep, 1], index[keep, 0]), 1.0)
    tv = 0.5 * np.abs(counts / N - exact).sum()
    fd = cloud.FieldData
    print(f'{name:23} | {seconds:7.2f} | {fd["AcceptanceRate"][0]:10.3f} | '
          f'{fd["EffectiveSampleSize"][0]:7.0f} | {tv:.4f}')
    Delete(s)
