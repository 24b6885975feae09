"""Composite inputs sampled as one volume under MPI (pvbatch), against the serial ones.

    pvbatch test_mpi_composite.py <plugin> reference <file.npz>          (one rank)
    mpirun -np 2 pvbatch --symmetric test_mpi_composite.py <plugin> compare <file.npz>

Scenes (every leaf disjoint from the others along x, so that a leaf's points project to
pixel columns of their own when the viewer looks down z):
- group: GroupDatasets of two Wavelet images of different sizes (and so masses); under
  MPI every rank holds one extent piece of each block.
- partitioned: a ProgrammableSource making a vtkPartitionedDataSet of three partitions
  (two images, one tetrahedral grid) where partition k lives on rank k % ranks; the
  other ranks hold a null node or an empty image in its place (same flat indices).
- lopsided: the same volume with every partition on rank 0 (rank 1 holds only null and
  empty nodes: no leaf to sample, no points); compared with the partitioned reference.

Each run builds the pipeline fresh and updates the accumulators first, as a user's
pipeline does (the sampler executes on their request, no update of its own before).

Reference mode (one rank, plain pvbatch) saves, per scene, the TotalMass, each leaf's
mass (by flat index; checked against numpy: the transfer function of the point scalars
averaged over each cell's corners times its volume, 1e-9) and the images of the three
rendering models for two seeds (Count from the X-ray image). Compare mode (2 ranks,
pvbatch --symmetric: every rank runs the script and gathers with the global controller)
checks on every rank:
- the share: the ranks' counts sum to N; each rank's count is the largest-remainder share
  of the gathered PieceMasses (exactly, computed in numpy as metropolis::ShareByMass does)
  and within 1 of N PieceMass / TotalMass; each leaf's count is the largest-remainder share
  of the rank's count over its LeafMasses (exactly) and within 1 of
  rankCount LeafMass / PieceMass; CompositeIndex counts equal LeafNumberOfPoints; each
  block's total over the ranks is within (ranks holding it) + 1 points of
  N blockMass / TotalMass (two nested roundings: < 1 per rank for the leaf share, and the
  ranks' errors e_r sum to 0, so sum_r e_r m_rb / m_r < 1 with 2 ranks); the lopsided
  rank 0 draws all N;
- the masses: LeafMass = numpy mass of the rank's own data (1e-9); TotalMass = the sum of
  the PieceMasses (1e-12) = the serial TotalMass (1e-9 relative); the block masses summed
  over the ranks = the serial leaf masses (1e-9);
- the images: bit-identical on both ranks; NumberOfPoints = N and TotalMass = the
  sampler's; X-ray sum Estimate x pixel area = TotalMass (1e-9) and Count sums to N; the
  Count over a block's pixel columns is the block's points over the ranks (exactly), so
  that region's X-ray integral is N_b M / N (1e-9), within the share bound
  ((ranks holding it) + 1) M / N of the serial leaf mass (exact, no noise);
- per pixel against the serial image: T(a, b) = mean over the pixels with >= MIN_COUNT
  points in both of (E_a - E_b)^2 / (1/n_a + 1/n_b), n the pixels' X-ray Counts (for
  X-ray (n_a - n_b)^2 / (n_a + n_b), a two-sample chi-square per degree of freedom). Two
  unbiased independent images give T = (tau_a + tau_b) / 2, tau the chains' variance
  inflation (1 for independent points): T(2 ranks, serial) <= RATIO x the mean of
  T(2 ranks seeds 1, 2) and T(serial seeds 1, 2); and T(2 ranks seeds 1, 2) <= 2 x the
  serial one (the chains stop at the cut between the ranks' pieces: tau is ~1.25x there).
"""
import runpy
import sys
import time

import numpy as np
from share_reference import largest_remainder  # noqa: E402 (the script's folder)
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkParallelCore import vtkCommunicator, vtkMultiProcessController

START = time.time()
plugin, mode, path = sys.argv[1], sys.argv[2], sys.argv[3]
controller = vtkMultiProcessController.GetGlobalController()
RANKS = controller.GetNumberOfProcesses()
RANK = controller.GetLocalProcessId()


def setup():
    LoadPlugin(plugin, remote=False, ns=globals())
    if mode == 'compare':
        assert RANKS == 2, f'run under mpirun -np 2 (got {RANKS} ranks)'
        # The checks gather over the ranks from Python: every rank must run this script.
        from paraview.modules.vtkRemotingCore import vtkProcessModule
        assert vtkProcessModule.GetProcessModule().GetSymmetricMPIMode(), \
            'run pvbatch with --symmetric (every rank runs the script and joins the checks)'
    else:
        assert mode == 'reference' and RANKS == 1, 'the reference is made on one rank'


N = 400000
MODELS = ('XRay', 'Illuminant', 'AttenuatedIlluminant')
RESOLUTION = [64, 32]
SEEDS = (1, 2)
MIN_COUNT = 25      # pixels compared per pixel: at least this many points in both images
RATIO = 1.4         # allowed T(2 ranks, serial) / its expectation (see compare)
SLOTS = 8           # flat indices 0..7 (the scenes use 1..3)

# Pixel-centre intervals along x (= image u, viewer down z) holding each leaf's points:
# the leaves' x ranges with the gaps between them split in the middle.
REGIONS = {
    'group': {1: (-1e30, 18.0), 2: (18.0, 1e30)},              # x in [0, 16] and [20, 30]
    'partitioned': {1: (-1e30, 7.0), 2: (7.0, 15.0), 3: (15.0, 1e30)},  # [0,6] [8,14] [16,22]
}

PARTITIONS = r'''
import numpy as np
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPartitionedDataSet, vtkUnstructuredGrid
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
from vtkmodules.vtkParallelCore import vtkMultiProcessController
from vtkmodules.util.numpy_support import numpy_to_vtk

def image(dims, origin, spacing):
    im = vtkImageData()
    im.SetDimensions(dims); im.SetOrigin(origin); im.SetSpacing(spacing)
    z, y, x = np.meshgrid(*[origin[a] + spacing[a] * np.arange(dims[a]) for a in (2, 1, 0)],
                          indexing='ij')
    v = 0.3 + np.exp(-((x - origin[0] - 3.0) ** 2 + (y - 2.0) ** 2 + (z - 2.0) ** 2) / 4.0)
    a = numpy_to_vtk(np.ascontiguousarray(v.ravel(), dtype=np.float64), deep=1)
    a.SetName('Scalar')
    im.GetPointData().AddArray(a)
    return im

def tetrahedra(dims, origin, spacing):
    t = vtkDataSetTriangleFilter()
    t.SetInputData(image(dims, origin, spacing))
    t.Update()
    ug = vtkUnstructuredGrid()
    ug.ShallowCopy(t.GetOutput())
    return ug

c = vtkMultiProcessController.GetGlobalController()
rank = c.GetLocalProcessId() if c else 0
ranks = c.GetNumberOfProcesses() if c else 1
makers = [lambda: image((13, 9, 9), (0.0, 0.0, 0.0), (0.5, 0.5, 0.5)),
          lambda: tetrahedra((7, 6, 5), (8.0, 0.0, 0.0), (1.0, 0.5, 1.0)),
          lambda: image((25, 29, 13), (16.0, 0.0, 0.0), (0.25, 0.25, 0.3333333333333333))]
pds = vtkPartitionedDataSet()
pds.SetNumberOfPartitions(len(makers))
for k, make in enumerate(makers):
    owner = 0 if LOPSIDED else k % ranks
    if owner == rank:
        pds.SetPartition(k, make())
    elif k == 1:
        pds.SetPartition(k, vtkImageData())   # an empty image: no cells, skipped silently
    # else: a null node
self.GetOutputDataObject(0).ShallowCopy(pds)
'''


def scene(kind):
    """(source proxy, transfer function points, scalars)."""
    if kind == 'group':
        a = Wavelet(WholeExtent=[0, 16, 0, 12, 0, 10], Center=[8.0, 6.0, 5.0])
        b = Wavelet(WholeExtent=[20, 30, -6, 6, 0, 14], Center=[25.0, 0.0, 7.0])
        return GroupDatasets(Input=[a, b]), [30.0, 0.0, 0.5, 0.0, 280.0, 1.0, 0.5, 0.0], \
            ['POINTS', 'RTData']
    script = f'LOPSIDED = {kind == "lopsided"}\n' + PARTITIONS
    source = ProgrammableSource(OutputDataSetType='vtkPartitionedDataSet', Script=script)
    return source, [0.0, 0.0, 0.5, 0.0, 2.0, 2.0, 0.5, 0.0], ['POINTS', 'Scalar']


def field(data, name):
    a = data.GetFieldData().GetArray(name)
    assert a is not None, f'field array {name} missing'
    return np.array([a.GetComponent(i, 0) for i in range(a.GetNumberOfTuples())])


def allreduce(values, op=vtkCommunicator.SUM_OP):
    """The element-wise reduction of a small float64 array over the ranks."""
    send = numpy_to_vtk(np.ascontiguousarray(values, dtype=np.float64), deep=1)
    receive = send.NewInstance()
    receive.SetNumberOfComponents(send.GetNumberOfComponents())
    receive.SetNumberOfTuples(send.GetNumberOfTuples())
    assert controller.AllReduce(send, receive, op), 'AllReduce failed'
    return vtk_to_numpy(receive).astype(np.float64).copy()


def exact_leaf_masses(composite, tf, name):
    """{flat index: mass} of the leaves this rank holds, in numpy: the transfer function
    (piecewise linear, clamped) of the point scalars, averaged over each cell's corners
    (the sampler's pre-classified cell mean), times the cell volume."""
    from vtkmodules.vtkCommonDataModel import vtkImageData
    xs, ys = tf[0::4], tf[1::4]
    masses = {}
    it = composite.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        ds = it.GetCurrentDataObject()
        if ds is not None and ds.GetNumberOfCells() > 0:
            rho = np.interp(vtk_to_numpy(ds.GetPointData().GetArray(name)).astype(np.float64),
                            xs, ys)
            if isinstance(ds, vtkImageData):
                nx, ny, nz = ds.GetDimensions()
                r = rho.reshape(nz, ny, nx)
                mean = sum(r[c:nz - 1 + c, b:ny - 1 + b, a:nx - 1 + a]
                           for a in (0, 1) for b in (0, 1) for c in (0, 1)) / 8.0
                masses[it.GetCurrentFlatIndex()] = float(mean.sum() * np.prod(ds.GetSpacing()))
            else:
                cells = ds.GetCells()
                offsets = vtk_to_numpy(cells.GetOffsetsArray()).astype(np.int64)
                connectivity = vtk_to_numpy(cells.GetConnectivityArray()).astype(np.int64)
                assert np.all(np.diff(offsets) == 4), 'tetrahedra only'
                ids = connectivity.reshape(-1, 4)
                x = vtk_to_numpy(ds.GetPoints().GetData()).astype(np.float64)[ids]
                volume = np.abs(np.einsum('ij,ij->i', x[:, 1] - x[:, 0],
                                          np.cross(x[:, 2] - x[:, 0], x[:, 3] - x[:, 0]))) / 6
                masses[it.GetCurrentFlatIndex()] = float((rho[ids].mean(axis=1) * volume).sum())
        it.GoToNextItem()
    return masses


def run(kind, seed):
    """Sample the scene and make the three images; returns (cloud facts, images)."""
    source, tf, scalars = scene(kind)
    function = CreatePiecewiseFunction(Points=tf)
    sampler = MetropolisPointSampler(Input=source, Scalars=scalars, TransferFunction=function,
                                     NumberOfPoints=N, Seed=seed)
    # Executions of the sampler: one for all three accumulators and both of its ports (a
    # port-1 request after a port-0 execution must find that piece up to date).
    executions = [0]
    sampler.GetClientSideObject().AddObserver(
        'StartEvent', lambda *args: executions.__setitem__(0, executions[0] + 1))
    if seed != SEEDS[0]:
        # Updated by itself first (port 0 only), as Show(sampler) does: the accumulators'
        # later requests of both ports must not execute it again.
        sampler.UpdatePipeline()
    images = {}
    for model in MODELS:
        accumulator = ParticleImageAccumulator(Input=OutputPort(sampler, 0),
                                               Source=OutputPort(sampler, 1),
                                               RenderingModel=model, Resolution=RESOLUTION)
        accumulator.UpdatePipeline()
        image = accumulator.GetClientSideObject().GetOutputDataObject(0)
        assert tuple(image.GetDimensions()[:2]) == tuple(RESOLUTION), image.GetDimensions()
        images[model] = vtk_to_numpy(image.GetPointData().GetArray('Estimate')).astype(
            np.float64).copy()
        images[f'{model}_points'] = float(field(image, 'NumberOfPoints')[0])
        images[f'{model}_total'] = float(field(image, 'TotalMass')[0])
        if model == 'XRay':
            images['count'] = vtk_to_numpy(image.GetPointData().GetArray('Count')).astype(
                np.int64).copy()
            du, dv = image.GetSpacing()[:2]
            images['area'] = du * dv
            images['u'] = image.GetOrigin()[0] + du * np.arange(RESOLUTION[0])
        Delete(accumulator)
    # The sampler ran on the accumulators' request (as in a user's pipeline: no update of
    # its own first); its port 0 is that execution's.
    cloud = sampler.GetClientSideObject().GetOutputDataObject(0)
    assert cloud is not None and cloud.IsA('vtkPolyData'), 'port 0 is one vtkPolyData'
    index = cloud.GetPointData().GetArray('CompositeIndex')
    facts = dict(
        executions=executions[0],
        points=cloud.GetNumberOfPoints(),
        total=float(field(cloud, 'TotalMass')[0]),
        piece=float(field(cloud, 'PieceMass')[0]) if mode == 'compare' else None,
        leaf_index=field(cloud, 'LeafCompositeIndex').astype(np.int64),
        leaf_mass=field(cloud, 'LeafMass'),
        leaf_points=field(cloud, 'LeafNumberOfPoints').astype(np.int64),
        index=(vtk_to_numpy(index).astype(np.int64).ravel() if index is not None and
               cloud.GetNumberOfPoints() > 0 else np.zeros(0, np.int64)))
    assert index is not None, 'point array CompositeIndex'
    facts['exact'] = exact_leaf_masses(source.GetClientSideObject().GetOutputDataObject(0),
                                       tf, scalars[1])
    Delete(sampler)
    Delete(function)
    return facts, images


def statistic(model, a, b, count_a, count_b):
    """T(a, b): the mean per-pixel squared difference over its expected size from the
    counts (see the docstring); and the number of pixels compared."""
    keep = (count_a >= MIN_COUNT) & (count_b >= MIN_COUNT)
    na, nb = count_a[keep].astype(np.float64), count_b[keep].astype(np.float64)
    if model == 'XRay':
        t = (na - nb) ** 2 / (na + nb)
    else:
        t = (a[keep] - b[keep]) ** 2 / (1.0 / na + 1.0 / nb)
    return float(t.mean()), int(keep.sum())


def region_counts(kind, images):
    """The X-ray Count over each leaf's pixel columns, by flat index."""
    count = images['count'].reshape(RESOLUTION[1], RESOLUTION[0])
    u = images['u']
    return {key: int(count[:, (u >= lo) & (u < hi)].sum())
            for key, (lo, hi) in REGIONS[kind].items()}


KINDS = ('group', 'partitioned') if mode == 'reference' else ('group', 'partitioned',
                                                                 'lopsided')


def make_reference():
    saved = {}
    for kind in KINDS:
        runs = [run(kind, seed) for seed in SEEDS]
        facts, first = runs[0]
        assert facts['points'] == N and first['count'].sum() == N
        exact = facts['exact']
        assert sorted(exact) == sorted(facts['leaf_index'].tolist()) == \
            sorted(REGIONS[kind]), (kind, sorted(exact), facts['leaf_index'])
        for key, mass in zip(facts['leaf_index'], facts['leaf_mass']):
            assert abs(mass - exact[key]) <= 1e-9 * exact[key], (kind, key, mass, exact[key])
        assert abs(first['XRay'].sum() * first['area'] - facts['total']) <= 1e-9 * facts['total']
        masses = np.zeros(SLOTS)
        masses[facts['leaf_index']] = facts['leaf_mass']
        regions = region_counts(kind, first)
        for key, n_b in regions.items():
            assert n_b == int((facts['index'] == key).sum()), (kind, key, n_b)
        saved[f'{kind}_total'] = facts['total']
        saved[f'{kind}_masses'] = masses
        saved[f'{kind}_count'] = first['count']
        saved[f'{kind}_count2'] = runs[1][1]['count']
        for model in MODELS:
            saved[f'{kind}_{model}'] = first[model]
            saved[f'{kind}_{model}2'] = runs[1][1][model]
            t, pixels = statistic(model, first[model], runs[1][1][model], first['count'],
                                  runs[1][1]['count'])
            saved[f'{kind}_{model}_noise'] = t
            print(f'{kind} {model}: T(seed 1, seed 2) = {t:.3f} over {pixels} pixels')
        print(f'{kind}: TotalMass {facts["total"]:.12g}, leaves '
              f'{dict(zip(facts["leaf_index"].tolist(), facts["leaf_mass"].tolist()))}, '
              f'region counts {regions}')
    np.savez(path, **saved)
    print(f'reference written ({time.time() - START:.1f} s)')


def compare():
    reference = np.load(path)
    failures = []

    def expect(condition, message):
        if not condition:
            failures.append(message)
            print(f'  FAIL [rank {RANK}] {message}', flush=True)

    for kind in KINDS:
        ref = 'partitioned' if kind == 'lopsided' else kind
        facts, images = run(kind, SEEDS[0])
        n_r, M, m_r = facts['points'], facts['total'], facts['piece']
        expect(facts['executions'] == 1,
               f'{kind}: the sampler executed {facts["executions"]} times for three '
               'accumulators (once expected)')
        # The share over the ranks.
        counts = allreduce(np.eye(RANKS)[RANK] * n_r).astype(np.int64)
        pieces = allreduce(np.eye(RANKS)[RANK] * m_r)
        expect(counts.sum() == N, f'{kind}: the ranks drew {counts.tolist()}, sum != {N}')
        expect(abs(M - pieces.sum()) <= 1e-12 * M,
               f'{kind}: TotalMass {M!r} != sum of PieceMass {pieces.sum()!r}')
        expect(abs(n_r - N * m_r / M) < 1.0, f'{kind}: rank {RANK} drew {n_r}, N PieceMass / '
               f'TotalMass = {N * m_r / M:.3f}')
        expect(counts.tolist() == largest_remainder(pieces.tolist(), N),
               f'{kind}: rank counts {counts.tolist()} != largest remainder '
               f'{largest_remainder(pieces.tolist(), N)} of {pieces.tolist()}')
        # The share over this rank's leaves.
        leaf_index, leaf_mass, leaf_points = facts['leaf_index'], facts['leaf_mass'], \
            facts['leaf_points']
        expect(abs(leaf_mass.sum() - m_r) <= 1e-12 * max(M, 1.0),
               f'{kind}: sum LeafMass {leaf_mass.sum()} != PieceMass {m_r}')
        expect(leaf_points.sum() == n_r, f'{kind}: LeafNumberOfPoints {leaf_points.tolist()} '
               f'do not sum to the rank\'s {n_r} points')
        expect(sorted(facts['exact']) == sorted(leaf_index.tolist()),
               f'{kind}: leaves sampled {sorted(leaf_index.tolist())}, the rank holds '
               f'{sorted(facts["exact"])}')
        for key, mass in zip(leaf_index, leaf_mass):
            exact = facts['exact'].get(int(key), float('nan'))
            expect(abs(mass - exact) <= 1e-9 * exact,
                   f'{kind}: leaf {key} LeafMass {mass!r} != numpy mass of the rank\'s '
                   f'data {exact!r}')
        for key, mass, n_l in zip(leaf_index, leaf_mass, leaf_points):
            expect(int((facts['index'] == key).sum()) == n_l,
                   f'{kind}: leaf {key}: {int((facts["index"] == key).sum())} points carry its '
                   f'CompositeIndex, LeafNumberOfPoints says {n_l}')
            if m_r > 0:
                expect(abs(n_l - n_r * mass / m_r) < 1.0,
                       f'{kind}: leaf {key} drew {n_l}, rankCount LeafMass / PieceMass = '
                       f'{n_r * mass / m_r:.3f}')
        expect(leaf_points.tolist() == largest_remainder(leaf_mass.tolist(), n_r),
               f'{kind}: leaf counts {leaf_points.tolist()} != largest remainder '
               f'{largest_remainder(leaf_mass.tolist(), n_r)}')
        expect(set(np.unique(facts['index']).tolist()) <= set(leaf_index.tolist()),
               f'{kind}: CompositeIndex values outside LeafCompositeIndex')
        # Per block over the ranks: slot = flat index.
        local_mass, local_points, local_holds = np.zeros(SLOTS), np.zeros(SLOTS), np.zeros(SLOTS)
        local_mass[leaf_index] = leaf_mass
        local_points[leaf_index] = leaf_points
        local_holds[leaf_index] = leaf_mass > 0
        block_mass, block_points = allreduce(local_mass), allreduce(local_points).astype(np.int64)
        holders = allreduce(local_holds).astype(np.int64)
        # A rank's count is off its quota by < 1, and so is each leaf's off its share of the
        # rank's count: a block's total is off N m_b / M by < (ranks holding it) for the
        # second rounding plus |e_0 w_0 + e_1 w_1| < 1 for the first (e_0 = -e_1, the ranks'
        # rounding errors sum to 0; w_r = m_rb / m_r in [0, 1]).
        serial_masses = reference[f'{ref}_masses']
        serial_total = float(reference[f'{ref}_total'])
        for key in np.nonzero(serial_masses)[0]:
            quota = N * block_mass[key] / M
            bound = holders[key] + 1
            expect(abs(block_points[key] - quota) < bound,
                   f'{kind}: block {key}: {block_points[key]} points over the ranks, N m_b / M = '
                   f'{quota:.3f} (bound {bound})')
            expect(abs(block_mass[key] - serial_masses[key]) <= 1e-9 * serial_masses[key],
                   f'{kind}: block {key} mass over the ranks {block_mass[key]!r} != serial '
                   f'{serial_masses[key]!r}')
        expect(set(np.nonzero(block_mass)[0].tolist()) ==
               set(np.nonzero(serial_masses)[0].tolist()),
               f'{kind}: blocks with mass {np.nonzero(block_mass)[0].tolist()} != serial '
               f'{np.nonzero(serial_masses)[0].tolist()}')
        expect(abs(M - serial_total) <= 1e-9 * serial_total,
               f'{kind}: TotalMass {M!r} != serial {serial_total!r}')
        if kind == 'lopsided':
            expect(counts.tolist() == [N, 0],
                   f'lopsided: rank 1 holds no leaf, counts {counts.tolist()}')
        else:
            expect(all(0 < c < N for c in counts),
                   f'{kind}: both ranks sample ({counts.tolist()})')
        deviation = max(abs(block_points[k] - N * block_mass[k] / M)
                        for k in np.nonzero(serial_masses)[0])
        print(f'{kind}: rank {RANK} drew {n_r} of {N} (ranks {counts.tolist()}), leaves '
              f'{dict(zip(leaf_index.tolist(), leaf_points.tolist()))}, blocks '
              f'{dict((int(k), int(block_points[k])) for k in np.nonzero(serial_masses)[0])}, '
              f'largest block deviation from N m_b / M {deviation:.3f} points', flush=True)

        # The images: the same on every rank.
        for model in MODELS:
            estimate = images[model]
            spread = allreduce(estimate, vtkCommunicator.MAX_OP) - \
                allreduce(estimate, vtkCommunicator.MIN_OP)
            expect(np.all(spread == 0.0), f'{kind} {model}: the ranks\' images differ')
            expect(images[f'{model}_points'] == N,
                   f'{kind} {model}: NumberOfPoints {images[f"{model}_points"]} != {N}')
            expect(abs(images[f'{model}_total'] - M) <= 1e-12 * M,
                   f'{kind} {model}: TotalMass {images[f"{model}_total"]} != sampler\'s {M}')
            expect(np.all(np.isfinite(estimate)) and np.all(estimate >= 0.0),
                   f'{kind} {model}: Estimate not finite and >= 0')
        count = images['count']
        expect(count.sum() == N, f'{kind}: X-ray Count sums to {count.sum()}, not {N}')
        integral = images['XRay'].sum() * images['area']
        expect(abs(integral - M) <= 1e-9 * M,
               f'{kind}: X-ray sum Estimate x pixel area {integral!r} != TotalMass {M!r}')
        # Exact per-block regions: the Count over a leaf's columns is its points over the
        # ranks, so the region's X-ray integral is N_b M / N, within the share's bound of the
        # serial leaf mass.
        xray = images['XRay'].reshape(RESOLUTION[1], RESOLUTION[0])
        u = images['u']
        for key, n_b in region_counts(ref, images).items():
            expect(n_b == block_points[key],
                   f'{kind}: {n_b} X-ray counts over block {key}\'s pixels, it has '
                   f'{block_points[key]} points over the ranks')
            lo, hi = REGIONS[ref][key]
            region = xray[:, (u >= lo) & (u < hi)].sum() * images['area']
            expect(abs(region - n_b * M / N) <= 1e-9 * M,
                   f'{kind}: block {key} region integral {region} != N_b M / N {n_b * M / N}')
            expect(abs(region - serial_masses[key]) <= (holders[key] + 1) * M / N + 1e-9 * M,
                   f'{kind}: block {key} region integral {region} vs serial leaf mass '
                   f'{serial_masses[key]} (bound {(holders[key] + 1) * M / N:.3g})')
        # Per pixel against the serial images. Two images of independent runs differ by
        # T = (tau_a + tau_b) / 2 (in units of the per-pixel variance; tau the chains'
        # variance inflation): a second 2-rank seed gives tau_2ranks (higher than serial's:
        # the chains also stop at the cut between the ranks' pieces), the reference's two
        # serial seeds tau_serial; an unbiased 2-rank image meets T(2 ranks, serial) of
        # their mean, a biased one exceeds it.
        second_facts, second = run(kind, SEEDS[1])
        expect(second_facts['executions'] == 1,
               f'{kind}: updated first, the sampler executed {second_facts["executions"]} '
               'times in all for three accumulators (once expected)')
        for model in MODELS:
            t, pixels = statistic(model, images[model], reference[f'{ref}_{model}'], count,
                                  reference[f'{ref}_count'])
            own, _ = statistic(model, images[model], second[model], count, second['count'])
            serial = float(reference[f'{ref}_{model}_noise'])
            expected = 0.5 * (own + serial)
            if RANK == 0:   # the same image on every rank (checked above)
                print(f'{kind} {model}: T(2 ranks, serial) = {t:.4g} over {pixels} pixels; '
                      f'T(2 ranks seeds 1, 2) = {own:.4g}, T(serial seeds 1, 2) = '
                      f'{serial:.4g}: ratio {t / expected:.3f}', flush=True)
            expect(pixels >= 100, f'{kind} {model}: only {pixels} pixels compared')
            expect(t <= RATIO * expected,
                   f'{kind} {model}: T(2 ranks, serial) {t:.4g} > {RATIO} x {expected:.4g}, '
                   f'the mean of the 2-rank and serial two-seed T')
            expect(own <= 2.0 * serial,
                   f'{kind} {model}: the 2-rank images of two seeds differ by T {own:.4g}, '
                   f'more than twice the serial ones\' {serial:.4g}')

    # Every rank's verdict: all must pass.
    failed = allreduce(np.array([1.0 if failures else 0.0]), vtkCommunicator.MAX_OP)[0]
    print(f'rank {RANK}: {len(failures)} failures ({time.time() - START:.1f} s)', flush=True)
    if failed:
        raise SystemExit(1)
    if RANK == 0:
        print('mpi composite test passed')


if __name__ == '__main__':
    # ProgrammableSource runs its preamble (from numpy import *, from
    # vtkmodules.numpy_interface.algorithms import *: sum, max, ... over all ranks) in
    # __main__: run the test in a namespace of its own so that they stay Python's. No
    # sys.exit(0) anywhere: under pvbatch --symmetric it skips MPI_Finalize and mpirun
    # reports a failure; a failed check raises SystemExit(1) on every rank.
    runpy.run_path(__file__, run_name='metropolis_mpi_composite')
else:
    setup()
    if mode == 'reference':
        make_reference()
    else:
        compare()
