"""Distributed sampling and images under MPI (pvbatch), against the serial ones.

    pvbatch test_mpi.py <plugin> reference <file.npz>          (one rank)
    mpirun -np 2 pvbatch test_mpi.py <plugin> compare <file.npz>
    pvpython test_mpi.py <plugin> client <file.npz> <port>     (a 2-rank pvserver on port)

Scenes: the tornado (image data, split by extent over the ranks), the same tornado
tetrahedralised (unstructured pieces), and a density that lives in the first third along x
only (the second rank's piece has no mass). The reference run (one rank) makes each model's
image with two seeds; their RMS relative difference is the noise of two independent
images. Under MPI each rank samples its piece with its share of the points (N M_r / M) and
the accumulator reduces the per-pixel sums: each image must differ from the serial one by
no more than 1.5 times that noise, the counts must sum to N, the rank-0 share must be its
mass share, the same seed must give the same image twice, and the image streamed in 3
passes must equal the one-pass image.
"""
import sys

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm
from vtk.numpy_interface import dataset_adapter as dsa

plugin, mode, path = sys.argv[1], sys.argv[2], sys.argv[3]
if mode == 'client':
    # The GUI's route to a cluster: a client connected to pvserver ranks.
    Connect('localhost', int(sys.argv[4]))
    LoadPlugin(plugin, remote=True, ns=globals())
LoadPlugin(plugin, remote=False, ns=globals())
N = 300000
MODELS = ('XRay', 'Illuminant', 'AttenuatedIlluminant')
funnel = CreatePiecewiseFunction(Points=[0, 0, .5, 0, .2, 0, .5, 0, .32, 1, .5, 0])


KINDS = ('image', 'tetrahedra', 'lopsided')
# lopsided: rho = 1 - x / 12 for x < 12 only, so the rank holding x > 20 has no mass.
lopsided = CreatePiecewiseFunction(Points=[0, 1, .5, 0, 12, 0, .5, 0, 40, 0, .5, 0])


def scene(kind):
    if kind == 'lopsided':
        tornado = TornadoSource(Dimensions=[40, 36, 30])
        return Calculator(Input=tornado, Function='coordsX', ResultArrayName='X')
    tornado = TornadoSource(Dimensions=[40, 36, 30] if kind == 'image' else [24, 22, 20])
    return tornado if kind == 'image' else Tetrahedralize(Input=tornado)


def images(source, seed, kind):
    scalars = ['POINTS', 'X' if kind == 'lopsided' else 'VelocityMagnitude']
    function = lopsided if kind == 'lopsided' else funnel
    sampler = MetropolisPointSampler(Input=source, Scalars=scalars,
                                     TransferFunction=function, NumberOfPoints=N, Seed=seed)
    out = {}
    for model in MODELS:
        accumulator = ParticleImageAccumulator(Input=OutputPort(sampler, 0),
                                               Source=OutputPort(sampler, 1),
                                               RenderingModel=model, Resolution=[30, 27])
        accumulator.UpdatePipeline()
        image = dsa.WrapDataObject(sm.Fetch(accumulator))
        out[model] = np.asarray(image.PointData['Estimate']).copy()
        if model == 'XRay':
            out['count'] = np.asarray(image.PointData['Count']).copy()
        Delete(accumulator)
    return sampler, out


def rms_relative(a, b, reference):
    keep = reference > 0.25 * reference[reference > 0].mean()
    return float(np.sqrt(np.mean(((a[keep] - b[keep]) / reference[keep]) ** 2)))


def ramp_mass():
    """TotalMass without a transfer function: the default ramp spans the whole input's
    range, over all ranks (a rank's own range would give a different density)."""
    sampler = MetropolisPointSampler(Input=Wavelet(WholeExtent=[-10, 10, -10, 10, 0, 20]),
                                     Scalars=['POINTS', 'RTData'], NumberOfPoints=20000)
    data = sm.Fetch(sampler)
    mass = data.GetFieldData().GetArray('TotalMass').GetValue(0)
    Delete(sampler)
    return mass


if mode == 'reference':
    saved = {'ramp_mass': ramp_mass()}
    for kind in KINDS:
        source = scene(kind)
        _, first = images(source, 1, kind)
        _, second = images(source, 2, kind)
        for model in MODELS:
            saved[f'{kind}_{model}'] = first[model]
            saved[f'{kind}_{model}_noise'] = rms_relative(first[model], second[model], first[model])
            print(f'{kind} {model}: serial noise (RMS relative difference of two seeds) '
                  f'{saved[f"{kind}_{model}_noise"]:.4f}')
    np.savez(path, **saved)
    print('reference written')
    sys.exit(0)

reference = np.load(path)
mass = ramp_mass()
assert abs(mass - reference['ramp_mass']) <= 1e-9 * reference['ramp_mass'], \
    f'default ramp: TotalMass {mass} under MPI, {reference["ramp_mass"]} serially'
if mode == 'compare':
    from paraview.modules.vtkRemotingCore import vtkProcessModule  # noqa: E402
    ranks = vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
    assert ranks == 2, f'run under mpirun -np 2 (got {ranks} ranks)'
for kind in KINDS:
    source = scene(kind)
    sampler, distributed = images(source, 1, kind)
    assert distributed['count'].sum() == N, (kind, distributed['count'].sum())
    drawn = 'n/a (client)'
    if mode == 'compare':
        # Rank 0's share of the points is its share of the mass.
        local = sampler.GetClientSideObject().GetOutputDataObject(0)
        fd = local.GetFieldData()
        share = N * fd.GetArray('PieceMass').GetValue(0) / fd.GetArray('TotalMass').GetValue(0)
        assert abs(local.GetNumberOfPoints() - share) <= 1.0, (kind, local.GetNumberOfPoints(), share)
        if kind == 'lopsided':
            assert local.GetNumberOfPoints() == N, 'rank 1 holds no mass: rank 0 draws all'
        else:
            assert 0 < local.GetNumberOfPoints() < N, 'both ranks sample'
        drawn = local.GetNumberOfPoints()
    for model in MODELS:
        serial = reference[f'{kind}_{model}']
        noise = float(reference[f'{kind}_{model}_noise'])
        difference = rms_relative(distributed[model], serial, serial)
        print(f'{kind} {model}: 2 ranks vs serial {difference:.4f} (noise {noise:.4f}), '
              f'rank 0 drew {drawn} of {N}')
        assert difference < 1.5 * noise, (kind, model, difference, noise)
    # Streamed under MPI: each rank's sampler draws its share in 3 passes; the image equals
    # the one-pass distributed image (to rounding; counts exactly).
    for model in MODELS:
        streamed = ParticleImageAccumulator(Input=OutputPort(sampler, 0),
                                            Source=OutputPort(sampler, 1), RenderingModel=model,
                                            Resolution=[30, 27], NumberOfPasses=3)
        streamed.UpdatePipeline()
        data = dsa.WrapDataObject(sm.Fetch(streamed))
        estimate = np.asarray(data.PointData['Estimate'])
        scale = np.abs(distributed[model]).max()
        assert np.abs(estimate - distributed[model]).max() <= 1e-12 * scale, (kind, model)
        if model == 'XRay':
            assert np.array_equal(np.asarray(data.PointData['Count']), distributed['count'])
        Delete(streamed)
    print(f'{kind}: the 3-pass streamed images equal the one-pass images')
    # Deterministic: the same seed gives the same image again.
    sampler.Seed = 5
    sampler.UpdatePipeline()
    sampler.Seed = 1
    again = ParticleImageAccumulator(Input=OutputPort(sampler, 0), Source=OutputPort(sampler, 1),
                                     RenderingModel='XRay', Resolution=[30, 27])
    again.UpdatePipeline()
    repeat = np.asarray(dsa.WrapDataObject(sm.Fetch(again)).PointData['Estimate'])
    assert np.array_equal(repeat, distributed['XRay']), 'same seed, same image'
    # Updated by itself first (port 0 only, as Show does), the sampler must not execute
    # again when an accumulator then asks for both of its ports. (Counted on the object that
    # executes: under pvbatch; a pvserver client holds only a proxy.)
    executing = sampler.GetClientSideObject()
    runs = [0]
    if executing:
        executing.AddObserver('StartEvent', lambda *args: runs.__setitem__(0, runs[0] + 1))
    sampler.Seed = 7
    sampler.UpdatePipeline()
    later = ParticleImageAccumulator(Input=OutputPort(sampler, 0), Source=OutputPort(sampler, 1),
                                     RenderingModel='XRay', Resolution=[30, 27])
    later.UpdatePipeline()
    assert not executing or runs[0] == 1, f'{kind}: the sampler executed {runs[0]} times (once expected)'
    Delete(later)
print('mpi test passed')
