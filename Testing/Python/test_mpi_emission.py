"""The EmissionAbsorption picture under MPI against the serial one (pvbatch).

    pvbatch test_mpi_emission.py <plugin> reference <file.npz>          (one rank)
    mpirun -np 2 pvbatch test_mpi_emission.py <plugin> compare <file.npz>

The tornado (64 x 32 32 points, VelocityMagnitude) in the sampler's Opacity mode, its
colour map on the points, seen along -x: ParaView splits the image data along x, its
longest axis, so the two ranks hold bricks one behind the other along the rays and their
pictures must be composited front to back (a sum, as the other models reduce, or the
wrong order would put the back brick's colour in front). Each rank draws its share of
N = 1,500,000 points independently from its piece, its picture uses its own
Delta = PieceMass / (points A); the serial reference draws as many twice (seeds 3, 4).

Per pixel, the Alpha of the two runs differ by noise whose derived variance is
T^2 (exp(tau Delta_mpi) - 1) + T^2 (exp(tau Delta_ref) - 1) (Filters/Core/
EmissionAbsorption.h; tau from the reference's Alpha): the mean of z^2 over the lit
pixels is 1 within 0.35. The colour's noise has no closed form where the colour varies
along the ray, so each channel's mean squared difference from the first reference is
compared with the second reference's, two independent serial pictures of the same N:
their ratio is 1 within 0.5 (some 500 lit pixels). NumberOfPoints is N on both. The order matters here: with the
ranks composited back over front (mutation ea-layers-back-first) or summed, this test
fails (tried by hand; see Testing/mutations).
"""
import sys

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm
from paraview.vtk.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkParallelCore import vtkMultiProcessController

plugin, mode, path = sys.argv[1], sys.argv[2], sys.argv[3]
LoadPlugin(plugin, remote=False, ns=globals())

N = 1500000
RESOLUTION = [32, 32]

tornado = TornadoSource(Dimensions=[64, 32, 32])
opacity = CreatePiecewiseFunction(Points=[0.0, 0.0, 0.5, 0.0, 0.15, 0.0, 0.5, 0.0,
                                          0.32, 0.4, 0.5, 0.0, 0.5, 0.8, 0.5, 0.0])
colours = GetColorTransferFunction('VelocityMagnitude')
colours.ApplyPreset('Jet', True)
colours.RescaleTransferFunction(0.0, 0.5)
sampler = MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                 TransferFunction=opacity, ColorTransferFunction=colours,
                                 NumberOfPoints=N, Seed=3, SamplingMethod='Independent',
                                 Classification='PostClassification',
                                 TransferFunctionMode='Opacity',
                                 ScalarOpacityUnitDistance=2.0, GenerateVertices=0)
accumulator = ParticleImageAccumulator(Input=sampler, RenderingModel='EmissionAbsorption',
                                       ViewDirection=[-1.0, 0.0, 0.0], ViewUp=[0.0, 0.0, 1.0],
                                       Resolution=RESOLUTION)


def picture(seed):
    sampler.Seed = seed
    accumulator.UpdatePipeline()
    image = sm.Fetch(accumulator)
    points = image.GetFieldData().GetArray('NumberOfPoints').GetValue(0)
    assert points == N, (points, N)
    return (vtk_to_numpy(image.GetPointData().GetArray('Opacity')).copy(),
            vtk_to_numpy(image.GetPointData().GetArray('ColorEstimate')).copy(),
            image.GetFieldData().GetArray('OpticalDepthPerPoint').GetValue(0))


if mode == 'reference':
    alpha, colour, delta = picture(3)
    alpha2, colour2, _ = picture(4)
    np.savez(path, alpha=alpha, colour=colour, delta=delta, alpha2=alpha2, colour2=colour2)
    print('reference: Delta %.3g, mean alpha %.4f' % (delta, alpha.mean()))
    sys.exit(0)

alpha, colour, delta = picture(3)

controller = vtkMultiProcessController.GetGlobalController()
assert controller.GetNumberOfProcesses() == 2, controller.GetNumberOfProcesses()
reference = np.load(path)
t = 1.0 - reference['alpha']
lit = (reference['alpha'] > 0.02) & (t > 1e-6)
tau = -np.log(t[lit])
variance = t[lit] ** 2 * (np.expm1(tau * delta) + np.expm1(tau * reference['delta']))
z2 = np.mean((alpha[lit] - reference['alpha'][lit]) ** 2 / variance)
print('2 ranks: Delta %.3g (reference %.3g), %d lit pixels, mean z^2 of Alpha %.3f'
      % (delta, reference['delta'], lit.sum(), z2))
assert abs(z2 - 1.0) < 0.35, z2

# The colour: against the second serial picture's difference from the first.
ref_colour = reference['colour'][lit]
ratios = [np.mean((colour[lit, k] - ref_colour[:, k]) ** 2) /
          np.mean((reference['colour2'][lit, k] - ref_colour[:, k]) ** 2) for k in range(3)]
print('colour error over the serial pictures\' own difference:', ['%.2f' % r for r in ratios])
assert all(abs(r - 1.0) < 0.5 for r in ratios), ratios
