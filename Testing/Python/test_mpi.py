"""Distributed sampling and images under MPI (pvbatch or a pvserver), against the serial ones.

    pvbatch test_mpi.py <plugin> reference <file.npz>          (one rank)
    mpirun -np 2 pvbatch test_mpi.py <plugin> compare <file.npz>
    pvpython test_mpi.py <plugin> client <file.npz> <port>     (a 2-rank pvserver on port)

Scenes: the tornado (image data, split by extent over the ranks), the same tornado
tetrahedralised (unstructured pieces), and a density that lives in the first third along x
only (the second rank's piece has no mass). ParaView splits both tornadoes along x, the
viewer looks down z, so each rank's points land in pixel columns of their own (but the
boundary column). Under MPI each rank samples its piece with its share of the points
(N M_r / M) and the accumulator reduces the per-pixel sums.

Compare and client mode check the same things, through the server manager only (the
route a pvserver client has): each rank's point count and field data from the data
information gathered from that rank alone (vtkPVDataInformation.SetRank), one rank's
points with servermanager.Fetch(proxy, rank) (for the power below), the reduced images
with Fetch.

- The data: TotalMass on the ranks is the serial TotalMass (1e-9 relative), so the ranks'
  pieces together are the serial data set (see scene() for a tetrahedralisation that is
  not).
- The share, on every rank, for the Metropolis sampler: the ranks' counts sum to N; each
  rank's count is within 1 of N PieceMass / TotalMass and is exactly the
  largest-remainder share of the PieceMasses (metropolis::ShareByMass in numpy);
  TotalMass is the same on every rank and the sum of the PieceMasses (1e-12); the
  lopsided rank 0 draws all N.
- The share in the image alone (no field data): the X-ray Count image (30 x 27) of
  N = 300,000 points drawn with SamplingMethod Independent (each rank's points are exact
  independent draws from its piece, so the counts are multinomial and the noise is known
  exactly, with no chain correlation time to estimate) against the serial reference's
  Count image of N_REFERENCE = 600,000 independent draws. Per lit pixel (~500 points of
  the 300,000) the relative noise of the difference is ~ sqrt(1/500 + 1/1000) = 5.5%. The
  statistic is the two-sample (2 x B homogeneity) chi-square: one bin per pixel whose
  pooled count gives an expected count >= MIN_EXPECTED in the smaller sample (chosen from
  the pooled counts, on which the null distribution is conditioned), the other pixels
  lumped into one bin; X^2 = sum_b (a_b - N_a s_b)^2 / (N_a s_b) + (b_b - N_b s_b)^2 /
  (N_b s_b), s_b the pooled fraction of bin b, is chi-square with B - 1 degrees of
  freedom when both images come from one distribution (the distributed image is a sum of
  the ranks' multinomials with proportional counts, whose covariance is no larger, so the
  test is conservative). It fails above the 1 - ALPHA quantile of chi-square(B - 1),
  ALPHA = 1e-4 (Wilson-Hilferty: 737.5 for B - 1 = 600, 0.05 above the exact quantile).
  The largest per-pixel |z| is printed too (not asserted). The power against "each rank
  draws N / ranks" is computed from the run: each rank's conditional image c_r / n_r
  (rank 0's points binned here, the last rank's the rest of the reduced image) gives the
  expected images of the two shares, p = sum_r w_r c_r / n_r (w_r its mass share) and
  q = sum_r c_r / (ranks n_r); the noncentrality is lambda = N_a N_b / (N_a + N_b)
  sum_b (q_b - p_b)^2 / pi_b (pi the pooled expectation) and the power
  1 - P(chi-square(B - 1, lambda) <= threshold) (normal approximation) must be at least
  1 - ALPHA on the two scenes where both ranks hold mass. On the tornado rank 0 holds
  39.5% of the mass, so N / 2 is 26.7% too many points there and 17.4% too few on rank 1
  (per-pixel shifts of 5 and 3 noise sds): lambda ~ 8,500 against a threshold ~ 740.
- The three models' Metropolis images (N points, default chains) differ from the serial
  one by no more than 1.5 times the RMS relative difference of two serial seeds (the noise
  of two independent images, 14-20% a pixel: too coarse for a 27% share error, 0.278
  against 0.295 on the tornado; Illuminant and AttenuatedIlluminant do not depend on the
  share at all, since each rank's pixels are its own); the same seed gives the same
  image twice; the image streamed in 3 passes equals the one-pass image; the sampler
  executes once for both of its ports (under pvbatch: a client holds only a proxy).

The data, share and image checks of every scene are evaluated and printed (the share and
image verdicts side by side) before their failures, if any, stop the test.
"""
import math
import sys
import time

import numpy as np
from share_reference import largest_remainder  # noqa: E402 (the script's folder)
from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm
from vtk.numpy_interface import dataset_adapter as dsa
from paraview.modules.vtkRemotingCore import vtkPVDataInformation
from vtkmodules.util.numpy_support import vtk_to_numpy

START = time.time()
plugin, mode, path = sys.argv[1], sys.argv[2], sys.argv[3]
if mode == 'client':
    # The GUI's route to a cluster: a client connected to pvserver ranks.
    Connect('localhost', int(sys.argv[4]))
    LoadPlugin(plugin, remote=True, ns=globals())
LoadPlugin(plugin, remote=False, ns=globals())
N = 300000
N_REFERENCE = 600000        # the serial independent draws the share's image check compares with
ALPHA = 1e-4                # false-alarm probability of the image chi-square
Z_ALPHA = 3.719016485455709  # one-sided standard normal quantile of 1 - ALPHA
MIN_EXPECTED = 10           # a bin's expected count in the smaller sample
RESOLUTION = [30, 27]
MODELS = ('XRay', 'Illuminant', 'AttenuatedIlluminant')
funnel = CreatePiecewiseFunction(Points=[0, 0, .5, 0, .2, 0, .5, 0, .32, 1, .5, 0])


KINDS = ('image', 'tetrahedra', 'lopsided')
# lopsided: rho = 1 - x / 12 for x < 12 only, so the rank holding x > 20 has no mass.
lopsided = CreatePiecewiseFunction(Points=[0, 1, .5, 0, 12, 0, .5, 0, 40, 0, .5, 0])


def scene(kind):
    if kind == 'lopsided':
        tornado = TornadoSource(Dimensions=[40, 36, 30])
        return Calculator(Input=tornado, Function='coordsX', ResultArrayName='X')
    # 25 points along x: the rank-1 piece starts at cell 12. Tetrahedralize splits every
    # hexahedron into 5 tetrahedra in a checkerboard of the piece's own (i + j + k) parity,
    # so a piece starting at an odd cell is a different mesh, with a different linear
    # density (24 points: TotalMass 408.234 on 2 ranks, 403.837 serially).
    tornado = TornadoSource(Dimensions=[40, 36, 30] if kind == 'image' else [25, 22, 20])
    return tornado if kind == 'image' else Tetrahedralize(Input=tornado)


def make_sampler(source, kind, seed, points=N, method='Metropolis'):
    scalars = ['POINTS', 'X' if kind == 'lopsided' else 'VelocityMagnitude']
    function = lopsided if kind == 'lopsided' else funnel
    return MetropolisPointSampler(Input=source, Scalars=scalars, TransferFunction=function,
                                  NumberOfPoints=points, Seed=seed, SamplingMethod=method)


def images(source, seed, kind):
    sampler = make_sampler(source, kind, seed)
    out = {}
    for model in MODELS:
        accumulator = ParticleImageAccumulator(Input=OutputPort(sampler, 0),
                                               Source=OutputPort(sampler, 1),
                                               RenderingModel=model, Resolution=RESOLUTION)
        accumulator.UpdatePipeline()
        image = dsa.WrapDataObject(sm.Fetch(accumulator))
        out[model] = np.asarray(image.PointData['Estimate']).copy()
        if model == 'XRay':
            out['count'] = np.asarray(image.PointData['Count']).copy()
        Delete(accumulator)
    return sampler, out


def independent_xray(source, kind, points, seed):
    """The X-ray image of `points` independent draws: the sampler, the Count image and the
    image (for its pixel geometry)."""
    sampler = make_sampler(source, kind, seed, points, 'Independent')
    sampler.GenerateVertices = 0    # only the points are fetched (for the power)
    accumulator = ParticleImageAccumulator(Input=OutputPort(sampler, 0),
                                           Source=OutputPort(sampler, 1),
                                           RenderingModel='XRay', Resolution=RESOLUTION)
    accumulator.UpdatePipeline()
    image = sm.Fetch(accumulator)
    Delete(accumulator)
    count = vtk_to_numpy(image.GetPointData().GetArray('Count')).astype(np.int64)
    return sampler, count, image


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


def rank_outputs(sampler):
    """Every rank's own output of the sampler as the server manager sees it (the same route
    under pvbatch and from a pvserver client): the data information gathered from that rank
    alone, its point count and its field data's PieceMass and TotalMass (one-value arrays:
    their range is the value)."""
    outputs = []
    for rank in range(RANKS):
        info = vtkPVDataInformation()
        info.SetRank(rank)
        info.SetPortNumber(0)
        sampler.SMProxy.GatherInformation(info)
        fields = info.GetFieldDataInformation()
        value = lambda name: fields.GetArrayInformation(name).GetComponentRange(0)[0]  # noqa: E731
        outputs.append({'n': info.GetNumberOfPoints(), 'piece': value('PieceMass'),
                        'total': value('TotalMass')})
    return outputs


def rank_points(sampler, rank):
    """The points of one rank's output, fetched to the client."""
    data = sm.Fetch(sampler, rank)
    if not data.GetNumberOfPoints():
        return np.zeros((0, 3))
    return vtk_to_numpy(data.GetPoints().GetData()).astype(np.float64)


def share_failures(kind, label, outputs):
    """The share checks (see the docstring); returns the failures' descriptions."""
    failures = []
    counts = [o['n'] for o in outputs]
    pieces = [o['piece'] for o in outputs]
    total = outputs[0]['total']
    if sum(counts) != N:
        failures.append(f'{label}: the ranks drew {counts}, summing to {sum(counts)}, not {N}')
    if any(o['total'] != total for o in outputs):
        failures.append(f'{label}: TotalMass differs over the ranks: {[o["total"] for o in outputs]}')
    if abs(sum(pieces) - total) > 1e-12 * total:
        failures.append(f'{label}: the PieceMasses {pieces} do not sum to TotalMass {total}')
    for rank, (n, piece) in enumerate(zip(counts, pieces)):
        share = N * piece / total
        if abs(n - share) > 1.0:
            failures.append(f'{label}: rank {rank} drew {n} points, its mass share is '
                            f'{share:.1f} (PieceMass {piece:.6g} of {total:.6g})')
    if counts != largest_remainder(pieces, N):
        failures.append(f'{label}: counts {counts}, largest-remainder share '
                        f'{largest_remainder(pieces, N)}')
    if kind == 'lopsided':
        if counts[0] != N:
            failures.append(f'{label}: rank 1 holds no mass, rank 0 must draw all {N} (drew {counts[0]})')
    elif not all(0 < n < N for n in counts):
        failures.append(f'{label}: both ranks must sample (drew {counts})')
    return failures


def chi_square_quantile(dof, z=Z_ALPHA):
    """Wilson-Hilferty: the quantile of chi-square(dof) at the standard normal quantile z
    (relative error < 1e-3 at dof >= 100 in the upper tail used here)."""
    c = 2.0 / (9.0 * dof)
    return dof * (1.0 - c + z * math.sqrt(c)) ** 3


def normal_cdf(x):
    return 0.5 * math.erfc(-x / math.sqrt(2.0))


def bins_of(a, b):
    """The bins of the homogeneity test, chosen from the pooled counts only: one per pixel
    with an expected count >= MIN_EXPECTED in the smaller sample, the rest lumped together.
    Returns a function that maps a per-pixel vector to the per-bin vector."""
    n_a, n_b = a.sum(), b.sum()
    expected_small = (a + b) * min(n_a, n_b) / float(n_a + n_b)
    keep = expected_small >= MIN_EXPECTED
    rest = ~keep

    def per_bin(v):
        v = np.asarray(v, dtype=np.float64)
        lumped = v[rest].sum()
        return np.append(v[keep], lumped) if (a[rest].sum() + b[rest].sum()) > 0 else v[keep]
    return per_bin


def homogeneity(a, b):
    """Two-sample chi-square of the Count images a (distributed) and b (serial reference):
    statistic, degrees of freedom, threshold, max per-pixel |z| and the binning."""
    per_bin = bins_of(a, b)
    a_b, b_b = per_bin(a), per_bin(b)
    n_a, n_b = a_b.sum(), b_b.sum()
    s = (a_b + b_b) / (n_a + n_b)
    statistic = float(np.sum((a_b - n_a * s) ** 2 / (n_a * s) + (b_b - n_b * s) ** 2 / (n_b * s)))
    dof = len(a_b) - 1
    z = (a_b / n_a - b_b / n_b) / np.sqrt(s * (1.0 / n_a + 1.0 / n_b))
    return statistic, dof, chi_square_quantile(dof), float(np.abs(z).max()), per_bin


def pixel_of(points, image):
    """The flat pixel index of each point (Docs/Accumulator.md, the pixel mapping)."""
    fd = image.GetFieldData()
    right = np.array([fd.GetArray('ViewRight').GetValue(i) for i in range(3)])
    up = np.array([fd.GetArray('ViewUp').GetValue(i) for i in range(3)])
    origin, spacing, dims = image.GetOrigin(), image.GetSpacing(), image.GetDimensions()
    index = []
    for axis, direction in ((0, right), (1, up)):
        start = origin[axis] - 0.5 * spacing[axis]
        i = np.floor((points @ direction - start) / spacing[axis]).astype(np.int64)
        index.append(np.clip(i, 0, dims[axis] - 1))
    return index[0] + dims[0] * index[1]


def equal_share_power(sampler, outputs, counts, image, per_bin, n_reference):
    """Noncentrality of the chi-square against 'every rank draws N / ranks', from each
    rank's conditional image c_r / n_r (ranks 0 .. R-2 from their own points binned here,
    the last one as the rest of the reduced image) and its mass share (PieceMass of
    `outputs`, the same pieces)."""
    pixels = image.GetNumberOfPoints()
    total = outputs[0]['total']
    points = [rank_points(sampler, r) for r in range(RANKS - 1)]
    binned = [np.bincount(pixel_of(p, image), minlength=pixels) for p in points]
    # (a point on a pixel edge may land on the other side here than in the accumulator's
    # own arithmetic: 22 of the 300,000 tornado points, binned all here; hence the clip)
    binned.append(np.maximum(counts - sum(binned), 0))
    drawn = [len(p) for p in points] + [int(counts.sum()) - sum(len(p) for p in points)]
    conditional = [c / max(n, 1) for c, n in zip(binned, drawn)]
    p = per_bin(sum(o['piece'] / total * c for o, c in zip(outputs, conditional)))
    q = per_bin(sum(c / len(outputs) for c in conditional))
    pi = (N * q + n_reference * p) / (N + n_reference)
    keep = pi > 0
    return N * n_reference / float(N + n_reference) * float(np.sum((q[keep] - p[keep]) ** 2 / pi[keep]))


def power_of(lam, dof, threshold):
    """P(noncentral chi-square(dof, lam) > threshold), normal approximation (mean dof + lam,
    variance 2 (dof + 2 lam))."""
    return normal_cdf((dof + lam - threshold) / math.sqrt(2.0 * (dof + 2.0 * lam)))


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
        sampler, count, _ = independent_xray(source, kind, N_REFERENCE, 3)
        assert count.sum() == N_REFERENCE, (kind, count.sum())
        saved[f'{kind}_independent_count'] = count
        saved[f'{kind}_total_mass'] = sampler.GetDataInformation().DataInformation \
            .GetFieldDataInformation().GetArrayInformation('TotalMass').GetComponentRange(0)[0]
        Delete(sampler)
    np.savez(path, **saved)
    print(f'reference written ({time.time() - START:.1f} s)')
    sys.exit(0)

reference = np.load(path)
RANKS = sm.ActiveConnection.GetNumberOfDataPartitions()
assert RANKS == 2, f'run on 2 ranks (mpirun -np 2 pvbatch, or a 2-rank pvserver): got {RANKS}'
mass = ramp_mass()
assert abs(mass - reference['ramp_mass']) <= 1e-9 * reference['ramp_mass'], \
    f'default ramp: TotalMass {mass} under MPI, {reference["ramp_mass"]} serially'
failures = []
for kind in KINDS:
    failed_before = len(failures)
    source = scene(kind)
    sampler, distributed = images(source, 1, kind)
    if distributed['count'].sum() != N:
        failures.append(f'{kind}: the X-ray counts sum to {distributed["count"].sum()}, not {N}')
    metropolis_outputs = rank_outputs(sampler)
    share = share_failures(kind, f'{kind} Metropolis', metropolis_outputs)

    # The share seen in the X-ray image of independent draws alone.
    independent, counts, image = independent_xray(source, kind, N, 1)
    if counts.sum() != N:
        failures.append(f'{kind}: the independent X-ray counts sum to {counts.sum()}, not {N}')
    serial_mass = float(reference[f'{kind}_total_mass'])
    if abs(metropolis_outputs[0]['total'] - serial_mass) > 1e-9 * serial_mass:
        failures.append(f'{kind}: TotalMass {metropolis_outputs[0]["total"]} on {RANKS} ranks, '
                        f'{serial_mass} serially: the pieces are not the serial data set')
    serial_counts = reference[f'{kind}_independent_count'].astype(np.int64)
    statistic, dof, threshold, z_max, per_bin = homogeneity(counts, serial_counts)
    image_ok = statistic <= threshold
    drawn = [o['n'] for o in metropolis_outputs]
    shares = [N * o['piece'] / o['total'] for o in metropolis_outputs]
    print(f'{kind}: share check {"passed" if not share else "FAILED"}: ranks drew {drawn}, '
          f'mass shares {[round(s, 1) for s in shares]}')
    print(f'{kind}: image check {"passed" if image_ok else "FAILED"}: X-ray of {N} independent '
          f'draws on {RANKS} ranks vs {N_REFERENCE} serial: chi-square {statistic:.1f} on {dof} '
          f'degrees of freedom (threshold {threshold:.1f} at false alarm {ALPHA:g}, '
          f'z {(statistic - dof) / math.sqrt(2 * dof):.2f}), max per-pixel |z| {z_max:.2f}')
    failures += share
    if not image_ok:
        failures.append(f'{kind}: X-ray image of independent draws: chi-square {statistic:.1f} > '
                        f'{threshold:.1f} ({dof} degrees of freedom, false alarm {ALPHA:g})')
    if kind != 'lopsided':
        lam = equal_share_power(independent, metropolis_outputs, counts, image, per_bin,
                                N_REFERENCE)
        power = power_of(lam, dof, threshold)
        print(f'{kind}: power against N / {RANKS} points a rank: noncentrality {lam:.0f}, power '
              f'1 - {1 - power:.1e} (mass shares '
              f'{[round(o["piece"] / o["total"], 4) for o in metropolis_outputs]})')
        if not power >= 1 - ALPHA:
            failures.append(f'{kind}: the image check has power {power:.6f} < {1 - ALPHA} '
                            f'against an equal share')
    Delete(independent)

    for model in MODELS:
        serial = reference[f'{kind}_{model}']
        noise = float(reference[f'{kind}_{model}_noise'])
        difference = rms_relative(distributed[model], serial, serial)
        print(f'{kind} {model}: 2 ranks vs serial {difference:.4f} (noise {noise:.4f})')
        if not difference < 1.5 * noise:
            failures.append(f'{kind} {model}: RMS relative difference {difference:.4f} '
                            f'>= 1.5 x noise {noise:.4f}')
    if len(failures) > failed_before:
        continue    # this scene's verdicts are printed; the next scene's are still wanted
    # Streamed under MPI: each rank's sampler draws its share in 3 passes; the image equals
    # the one-pass distributed image (to rounding; counts exactly).
    for model in MODELS:
        streamed = ParticleImageAccumulator(Input=OutputPort(sampler, 0),
                                            Source=OutputPort(sampler, 1), RenderingModel=model,
                                            Resolution=RESOLUTION, NumberOfPasses=3)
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
                                     RenderingModel='XRay', Resolution=RESOLUTION)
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
                                     RenderingModel='XRay', Resolution=RESOLUTION)
    later.UpdatePipeline()
    assert not executing or runs[0] == 1, f'{kind}: the sampler executed {runs[0]} times (once expected)'
    Delete(later)
if failures:
    print('FAILED:\n  ' + '\n  '.join(failures))
    sys.exit(1)
print(f'mpi test passed ({time.time() - START:.1f} s)')
