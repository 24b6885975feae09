"""Shared by the benchmarks: the default scene and its exact block masses.

The tornado on D^3 points with the default transfer function (0 below a velocity
magnitude of 0.2, linear to 1 at 0.32). Under pre-classification a voxel's mass is its
volume times the mean of its corner densities, so the exact mass of each block of B^3
voxels is a sum of those; points are compared with it by the total-variation distance.
"""
import argparse
import time

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm
from vtk.numpy_interface import dataset_adapter as dsa

FUNNEL = [0, 0, .5, 0, .2, 0, .5, 0, .32, 1, .5, 0]


def parse(dimension, block, points, description):
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument('--plugin', required=True, help='path of MetropolisSampling.so')
    parser.add_argument('--dimension', type=int, default=dimension)
    parser.add_argument('--block', type=int, default=block)
    parser.add_argument('--points', type=int, default=points)
    args = parser.parse_args()
    LoadPlugin(args.plugin, remote=False, ns=globals())
    return args


class Scene:
    def __init__(self, dimension, block):
        D, B = dimension, block
        self.tornado = TornadoSource(Dimensions=[D] * 3)
        self.funnel = CreatePiecewiseFunction(Points=FUNNEL)
        m = dsa.WrapDataObject(sm.Fetch(self.tornado)).PointData['VelocityMagnitude']
        rho = np.clip((m.reshape(D, D, D) - 0.2) / 0.12, 0.0, 1.0)  # z, y, x
        corners = sum(rho[a:D - 1 + a, b:D - 1 + b, c:D - 1 + c]
                      for a in (0, 1) for b in (0, 1) for c in (0, 1)) / 8.0
        self.block = B
        self.blocks = (D - 1) // B
        G = self.blocks
        exact = corners[:G * B, :G * B, :G * B].reshape(G, B, G, B, G, B).sum(axis=(1, 3, 5))
        self.exact = exact / corners.sum()

    def sample(self, **properties):
        """Sample with the given properties: (points as an array, field data, seconds)."""
        s = MetropolisPointSampler(Input=self.tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                   TransferFunction=self.funnel, GenerateVertices=0,
                                   **properties)
        start = time.perf_counter()
        s.UpdatePipeline()
        seconds = time.perf_counter() - start
        cloud = dsa.WrapDataObject(sm.Fetch(s))
        Delete(s)
        return np.asarray(cloud.Points), cloud.FieldData, seconds

    def tv_distance(self, x):
        """0.5 sum |observed - exact| over the blocks (points past the last block count
        in neither)."""
        B, G = self.block, self.blocks
        index = (x // B).astype(int)
        keep = (index < G).all(axis=1)
        counts = np.zeros((G, G, G))
        np.add.at(counts, (index[keep, 2], index[keep, 1], index[keep, 0]), 1.0)
        return 0.5 * np.abs(counts / len(x) - self.exact).sum()
