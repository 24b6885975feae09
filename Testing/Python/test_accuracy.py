"""The accuracy knob: metropolis_sampling.points_for_error chooses N for a target error.

On the tornado 96^3 (pixels = voxel columns looking down z, exact X-ray limit from the
voxels' closed-form masses), for targets 0.2, 0.1 and 0.05 the achieved RMS relative error
against the exact limit must lie within [0.7, 1.4] times the target. Prints the table of
requested versus achieved error.
"""
import sys

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm
from vtk.numpy_interface import dataset_adapter as dsa

LoadPlugin(sys.argv[1], remote=False, ns=globals())
import metropolis_sampling  # noqa: E402

D = 96
tornado = TornadoSource(Dimensions=[D] * 3)
m = dsa.WrapDataObject(sm.Fetch(tornado)).PointData['VelocityMagnitude']
rho = np.clip((np.asarray(m).reshape(D, D, D) - 0.2) / 0.12, 0.0, 1.0)
corners = sum(rho[a:D - 1 + a, b:D - 1 + b, c:D - 1 + c]
              for a in (0, 1) for b in (0, 1) for c in (0, 1)) / 8.0
exact = corners.sum(axis=0).ravel()
keep = exact >= 0.25 * exact[exact > 0].mean()
funnel = CreatePiecewiseFunction(Points=[0, 0, .5, 0, .2, 0, .5, 0, .32, 1, .5, 0])
sampler = MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                 TransferFunction=funnel, GenerateVertices=0, Seed=7)
image = ParticleImageAccumulator(Input=sampler, RenderingModel='XRay', Resolution=[D - 1, D - 1])
print('requested | points    | achieved')
for target in (0.2, 0.1, 0.05):
    n = metropolis_sampling.points_for_error(sampler, image, target, pilot=100000)
    sampler.Seed = 11
    estimate = np.asarray(dsa.WrapDataObject(sm.Fetch(image)).PointData['Estimate'])
    sampler.Seed = 7
    achieved = float(np.sqrt(np.mean(((estimate[keep] - exact[keep]) / exact[keep]) ** 2)))
    print(f'{target:9.3f} | {n:9d} | {achieved:.4f}')
    assert 0.7 * target <= achieved <= 1.4 * target, (target, n, achieved)
print('accuracy knob test passed')
