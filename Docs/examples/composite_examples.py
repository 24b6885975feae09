"""Composite and temporal inputs: multiblock, Exodus (IOSS), AMR and a .pvd time series.

Each example builds its own data with plain ParaView sources, writers and readers in a
temporary folder (removed at the end), runs the sampler and the accumulator on it and
prints the figures Docs/UserGuide.md quotes ("Composite data: multiblock, partitioned,
Exodus, AMR"):

    OMP_NUM_THREADS=2 pvpython --force-offscreen-rendering Docs/examples/composite_examples.py \
        --plugin build/lib/x86_64-linux-gnu/paraview-5.11/plugins/MetropolisSampling/MetropolisSampling.so

Optional words pick examples: multiblock exodus amr time (default: all). The exit status
is 1 if a check of what the documentation states fails.
"""
import argparse
import os
import shutil
import sys
import tempfile
import time

import numpy as np
from paraview import servermanager
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.util.vtkConstants import VTK_STRING
from vtkmodules.vtkCommonDataModel import vtkDataObject, vtkImageData
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument('--plugin', required=True, help='path of MetropolisSampling.so')
parser.add_argument('examples', nargs='*', help='multiblock exodus amr time (default: all)')
args = parser.parse_args()

LoadPlugin(args.plugin, remote=False, ns=globals())
SCRATCH = tempfile.mkdtemp(prefix='metropolis_examples_')
FAILURES = []


def check(condition, message):
    if not condition:
        FAILURES.append(message)
        print(f'  CHECK FAILED: {message}')


def data(proxy, port=0, time=None):
    """The proxy's output after an update (builtin session: the data object itself)."""
    if time is None:
        proxy.UpdatePipeline()
    else:
        proxy.UpdatePipeline(time)
    return proxy.GetClientSideObject().GetOutputDataObject(port)


def field(d, name):
    """A field-data array as a list (None if absent)."""
    a = d.GetFieldData().GetAbstractArray(name)
    if a is None:
        return None
    return [a.GetVariantValue(i).ToDouble() if a.IsNumeric() else a.GetVariantValue(i).ToString()
            for i in range(a.GetNumberOfValues())]


def set_ups(sampler):
    """How many times the sampler has built its set-up (an information-only property)."""
    sampler.UpdatePropertyInformation()
    return sampler.GetPropertyValue('NumberOfSetUps')


def time_steps(proxy):
    """The TIME_STEPS a filter's output reports to the pipeline."""
    proxy.UpdatePipelineInformation()
    info = proxy.GetClientSideObject().GetOutputInformation(0)
    key = vtkStreamingDemandDrivenPipeline.TIME_STEPS()
    return [info.Get(key, i) for i in range(info.Length(key))] if info.Has(key) else []


def leaves(composite):
    """[(flat index, data set)] in iterator order."""
    out = []
    it = composite.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        out.append((it.GetCurrentFlatIndex(), it.GetCurrentDataObject()))
        it.GoToNextItem()
    return out


class Messages:
    """Catches the errors and warnings one filter emits (instead of printing them)."""

    def __init__(self, proxy):
        self.errors, self.warnings = [], []

        @calldata_type(VTK_STRING)
        def on_error(obj, event, text):
            self.errors.append(text.strip())

        @calldata_type(VTK_STRING)
        def on_warning(obj, event, text):
            self.warnings.append(text.strip())

        self._keep = (on_error, on_warning)
        proxy.GetClientSideObject().AddObserver('ErrorEvent', on_error)
        proxy.GetClientSideObject().AddObserver('WarningEvent', on_warning)


def report_leaves(cloud, n):
    """Prints the per-leaf field data and checks the share rule: each leaf within one
    point of N m_i / M, the counts summing to N, CompositeIndex matching the counts."""
    index = field(cloud, 'LeafCompositeIndex')
    mass = field(cloud, 'LeafMass')
    count = field(cloud, 'LeafNumberOfPoints')
    total = field(cloud, 'TotalMass')[0]
    per_point = vtk_to_numpy(cloud.GetPointData().GetArray('CompositeIndex'))
    print(f'  TotalMass {total:.6g} (sum of LeafMass {sum(mass):.6g}), '
          f'{cloud.GetNumberOfPoints()} points, AcceptanceRate '
          f'{field(cloud, "AcceptanceRate")[0]:.3f}, EffectiveSampleSize '
          f'{field(cloud, "EffectiveSampleSize")[0]:.0f}')
    for k, m, c, h, a in zip(index, mass, count, field(cloud, 'LeafCharacteristicCellSize'),
                             field(cloud, 'LeafAcceptanceRate')):
        exact = n * m / total
        print(f'  leaf {int(k)}: LeafMass {m:.6g}, LeafNumberOfPoints {int(c)} '
              f'(N m/M = {exact:.2f}), h {h:.4g}, acceptance {a:.3f}')
        check(abs(c - exact) < 1.0, f'leaf {int(k)}: {c} points, N m / M = {exact}')
        check(int((per_point == k).sum()) == c, f'leaf {int(k)}: CompositeIndex count')
    check(sum(count) == n == cloud.GetNumberOfPoints(), f'counts {count} sum to N = {n}')
    check(abs(sum(mass) - total) <= 1e-12 * total, 'TotalMass = sum of LeafMass')


# ---------------------------------------------------------------------------------------

def example_multiblock():
    """Two image blocks side by side (GroupDatasets) as one volume: one point budget."""
    a = Wavelet(WholeExtent=[0, 10, 0, 8, 0, 6])
    b = Wavelet(WholeExtent=[13, 21, -4, 4, 0, 8])
    group = GroupDatasets(Input=[a, b])
    n = 200000
    # No transfer function: the ramp over RTData's range in the whole multiblock.
    sampler = MetropolisPointSampler(Input=group, Scalars=['POINTS', 'RTData'],
                                     NumberOfPoints=n, Seed=1)
    start = time.time()
    cloud = data(sampler)
    ranges = [l.GetPointData().GetArray('RTData').GetRange() for _, l in leaves(data(group))]
    print(f'  GroupDatasets -> {data(group).GetClassName()}; RTData ranges '
          f'{[tuple(round(v, 2) for v in r) for r in ranges]}; sampled in '
          f'{time.time() - start:.2f} s')
    report_leaves(cloud, n)
    # (cloud is the sampler's live output: keep its figures before it executes again)
    first_masses, first_counts = field(cloud, 'LeafMass'), field(cloud, 'LeafNumberOfPoints')
    lo, hi = min(r[0] for r in ranges), max(r[1] for r in ranges)
    ramp = CreatePiecewiseFunction(Points=[lo, 0.0, 0.5, 0.0, hi, 1.0, 0.5, 0.0])
    explicit = MetropolisPointSampler(Input=group, Scalars=['POINTS', 'RTData'],
                                      TransferFunction=ramp, NumberOfPoints=1000)
    same = np.allclose(field(data(explicit), 'LeafMass'), first_masses, rtol=1e-12)
    print(f'  the default ramp spans the whole range [{lo:.2f}, {hi:.2f}] (an explicit ramp '
          f'over it gives the same LeafMass: {same})')
    check(same, 'the default ramp spans the whole composite')
    field_port = data(sampler, 1)
    print(f'  port 1 (Density Field): {field_port.GetClassName()} of '
          f'{len(leaves(field_port))} blocks, each with rho at its points (Density): '
          f'{[l.GetPointData().GetArray("Density") is not None for _, l in leaves(field_port)]}')
    check(field_port.IsA('vtkMultiBlockDataSet'), 'port 1 keeps the multiblock structure')

    # The accumulator: the cloud and the composite Density Field (z_max from the grid).
    xray = ParticleImageAccumulator(Input=OutputPort(sampler, 0), Source=OutputPort(sampler, 1),
                                    RenderingModel='XRay', Resolution=[42, 24])
    image = data(xray)
    count = vtk_to_numpy(image.GetPointData().GetArray('Count'))
    u = image.GetOrigin()[0] + image.GetSpacing()[0] * np.arange(image.GetDimensions()[0])
    left = int(count.reshape(image.GetDimensions()[1], -1)[:, u < 11.5].sum())
    first = int(first_counts[0])
    print(f'  XRay {image.GetDimensions()[:2]}: Count sums to {int(count.sum())}; the pixel '
          f'columns left of x = 11.5 hold {left} (block 1 has {first})')
    check(int(count.sum()) == n and left == first, 'X-ray counts per block')
    attenuated = ParticleImageAccumulator(Input=OutputPort(sampler, 0),
                                          Source=OutputPort(sampler, 1),
                                          RenderingModel='AttenuatedIlluminant',
                                          Resolution=[42, 24])
    print(f'  AttenuatedIlluminant: ZMaxSource {field(data(attenuated), "ZMaxSource")[0]}')

    # A composite of point sets from ONE sampler (the cloud split by CompositeIndex):
    # reduced like ranks, the same image count for count.
    parts = [Threshold(Input=OutputPort(sampler, 0), Scalars=['POINTS', 'CompositeIndex'],
                       LowerThreshold=k - 0.5, UpperThreshold=k + 0.5,
                       ThresholdMethod='Between') for k in (1, 2)]
    split = GroupDatasets(Input=parts)
    split_xray = ParticleImageAccumulator(Input=split, Source=OutputPort(sampler, 1),
                                          RenderingModel='XRay', Resolution=[42, 24])
    same = np.array_equal(vtk_to_numpy(data(split_xray).GetPointData().GetArray('Count')),
                          count)
    print(f'  the cloud split into a {data(split).GetClassName()} of two point sets: the same '
          f'X-ray counts: {same}')
    check(same, 'composite points give the same image')

    # Points of two different samplers are refused (different TotalMass).
    one = MetropolisPointSampler(Input=a, Scalars=['POINTS', 'RTData'], NumberOfPoints=1000)
    two = MetropolisPointSampler(Input=b, Scalars=['POINTS', 'RTData'], NumberOfPoints=1000)
    clouds = GroupDatasets(Input=[one, two])
    mixed = ParticleImageAccumulator(Input=clouds)
    messages = Messages(mixed)
    data(mixed)
    refusal = messages.errors[0].split('): ', 1)[-1] if messages.errors else 'no error'
    print(f'  points of two samplers in one multiblock (the executive\'s "returned failure" '
          f'on stderr is expected): {refusal}')
    check('different TotalMass' in refusal, 'points of different samplers are refused')

    # A leaf that is no volume (a surface) is skipped, with one warning.
    sphere = Sphere()
    three = GroupDatasets(Input=[a, b, sphere])
    with_surface = MetropolisPointSampler(Input=three, Scalars=['POINTS', 'RTData'],
                                          NumberOfPoints=1000)
    messages = Messages(with_surface)
    skipped = data(with_surface)
    print(f'  a sphere added as a third block: {len(messages.warnings)} warning: '
          f'{messages.warnings[0].split("): ", 1)[-1] if messages.warnings else None}; '
          f'LeafCompositeIndex {[int(k) for k in field(skipped, "LeafCompositeIndex")]}')
    check(len(messages.warnings) == 1 and skipped.GetNumberOfPoints() == 1000, 'surface skipped')

    # Set-up reuse: what keeps it and what rebuilds it.
    built = set_ups(sampler)
    streamed = ParticleImageAccumulator(Input=OutputPort(sampler, 0),
                                        RenderingModel='AttenuatedIlluminant',
                                        NumberOfPasses=4, Resolution=[42, 24])
    start = time.time()
    data(streamed)
    after_stream = set_ups(sampler)
    print(f'  set-ups: {built} after the first run; a streamed attenuated image without '
          f'Source (2 sweeps x 4 passes, {time.time() - start:.2f} s): +{after_stream - built}')
    streamed.AttenuationA = 20.0
    data(streamed)
    after_again = set_ups(sampler)
    whole = servermanager.Fetch(sampler)     # a consumer of the whole cloud (one pass)
    after_whole = set_ups(sampler)
    sampler.Seed = 2
    data(streamed)
    after_seed = set_ups(sampler)
    print(f'  the same streamed run again (a new AttenuationA): +{after_again - after_stream};'
          f' then the whole cloud fetched ({whole.GetNumberOfPoints()} points, 1 pass instead '
          f'of 4): +{after_whole - after_again}; then a new Seed: +{after_seed - after_whole}')
    # The set-up depends on the data and the transfer function only: another number of
    # passes, the whole cloud and a new Seed re-run the chains on it.
    check(after_stream == built and after_again == after_stream and
          after_whole == after_again and whole.GetNumberOfPoints() == n and
          after_seed == after_whole, 'set-up reuse as documented')

    # The GUI's route: the same multiblock saved as .vtm (inline binary) and opened.
    name = os.path.join(SCRATCH, 'two_blocks.vtm')
    SaveData(name, proxy=group, DataMode='Binary')
    reader = OpenDataFile(name)
    again = MetropolisPointSampler(Input=reader, Scalars=['POINTS', 'RTData'],
                                   NumberOfPoints=n, Seed=1)
    read = data(again)
    print(f'  .vtm read back ({reader.GetXMLName()}): LeafMass {field(read, "LeafMass")}, '
          f'LeafNumberOfPoints {[int(c) for c in field(read, "LeafNumberOfPoints")]}')
    check(np.allclose(field(read, 'LeafMass'), first_masses, rtol=1e-12) and
          field(read, 'LeafNumberOfPoints') == first_counts,
          '.vtm gives the same masses and counts')
    for proxy in (again, reader, with_surface, three, sphere, mixed, clouds, one, two, streamed,
                  split_xray, split, *parts, attenuated, xray, explicit, sampler, group, a, b):
        Delete(proxy)


def example_exodus():
    """An Exodus II file of two tetrahedral element blocks, read by OpenDataFile."""
    from vtkmodules.vtkIOExodus import vtkExodusIIWriter
    wavelet = Wavelet(WholeExtent=[0, 8, 0, 8, 0, 8])
    parts = []
    for invert in (1, 0):   # x <= 4.5, x >= 4.5, as tetrahedra
        clip = Clip(Input=wavelet, ClipType='Plane', Invert=invert)
        clip.ClipType.Origin = [4.5, 0, 0]
        clip.ClipType.Normal = [1, 0, 0]
        parts.append(Tetrahedralize(Input=clip))
    name = os.path.join(SCRATCH, 'two_blocks.exo')
    writer = vtkExodusIIWriter()
    writer.SetFileName(name)
    writer.SetInputData(data(GroupDatasets(Input=parts)))
    writer.WriteAllTimeStepsOff()
    check(writer.Write() == 1, 'vtkExodusIIWriter wrote the file')

    reader = OpenDataFile(name)
    exo = data(reader)
    print(f'  OpenDataFile(.exo) -> {reader.GetXMLName()}: {exo.GetClassName()}, leaves '
          f'{[(k, l.GetClassName(), l.GetNumberOfCells()) for k, l in leaves(exo)]}, '
          f'point arrays {reader.PointData.keys()}')
    check(exo.IsA('vtkPartitionedDataSetCollection'), 'the IOSS reader gives a collection')
    n = 100000
    sampler = MetropolisPointSampler(Input=reader, Scalars=['POINTS', 'RTData'],
                                     NumberOfPoints=n)   # no function: the ramp of the whole
    report_leaves(data(sampler), n)
    image = data(ParticleImageAccumulator(Input=OutputPort(sampler, 0),
                                          Source=OutputPort(sampler, 1),
                                          RenderingModel='AttenuatedIlluminant'))
    print(f'  AttenuatedIlluminant {image.GetDimensions()[:2]}: ZMaxSource '
          f'{field(image, "ZMaxSource")[0]}, NumberOfPoints '
          f'{int(field(image, "NumberOfPoints")[0])}')


def example_amr():
    """ParaView's AMR Gaussian pulse: a 2-level overlapping AMR with cell data."""
    pulse = AMRGaussianPulseSource(Dimension='3D', RefinementRatio='2', RootSpacing=0.5,
                                   PulseAmplitude=1.0)
    amr = data(pulse)
    tf = [0.0, 0.0, 0.5, 0.0, 1.0, 1.0, 0.5, 0.0]            # rho = Gaussian-Pulse
    visible = every = 0.0
    for _, leaf in leaves(amr):
        rho = vtk_to_numpy(leaf.GetCellData().GetArray('Gaussian-Pulse')).astype(float)
        ghost = vtk_to_numpy(leaf.GetCellData().GetArray('vtkGhostType'))
        volume = float(np.prod(leaf.GetSpacing()))
        every += rho.sum() * volume
        visible += rho[(ghost & (1 | 8 | 32)) == 0].sum() * volume
    print(f'  {amr.GetClassName()}: {amr.GetNumberOfLevels()} levels, leaves '
          f'{[(k, l.GetClassName(), l.GetDimensions()) for k, l in leaves(amr)]}, cell arrays '
          f'{pulse.CellData.keys()}')
    n = 100000
    sampler = MetropolisPointSampler(Input=pulse, Scalars=['CELLS', 'Gaussian-Pulse'],
                                     TransferFunction=CreatePiecewiseFunction(Points=tf),
                                     StepLength=2, JumpInterval=5, NumberOfPoints=n)
    cloud = data(sampler)
    total = field(cloud, 'TotalMass')[0]
    print(f'  TotalMass {total:.6f}: the mass of the cells no finer level covers '
          f'{visible:.6f}; counting every level would give {every:.6f}')
    check(abs(total - visible) <= 1e-9 * visible, 'AMR: each region counted once')
    report_leaves(cloud, n)
    density = data(sampler, 1)
    print(f'  port 1: {density.GetClassName()}')
    image = data(ParticleImageAccumulator(Input=OutputPort(sampler, 0),
                                          Source=OutputPort(sampler, 1),
                                          RenderingModel='XRay'))
    print(f'  XRay {image.GetDimensions()[:2]}: Count sums to '
          f'{int(vtk_to_numpy(image.GetPointData().GetArray("Count")).sum())}')


def write_time_series(times, centre, sigma=0.08, dims=(33, 33, 33)):
    """One .vti (inline binary) per time of a Gaussian blob moving along x, and a .pvd."""
    from vtkmodules.vtkIOXML import vtkXMLImageDataWriter
    entries = []
    for k, t in enumerate(times):
        image = vtkImageData()
        image.SetDimensions(dims)
        image.SetSpacing([1.0 / (d - 1) for d in dims])
        z, y, x = np.meshgrid(*[np.linspace(0, 1, dims[a]) for a in (2, 1, 0)], indexing='ij')
        c = centre(t)
        blob = np.exp(-((x - c[0]) ** 2 + (y - c[1]) ** 2 + (z - c[2]) ** 2) / (2 * sigma ** 2))
        array = numpy_to_vtk(blob.ravel(), deep=1)
        array.SetName('Blob')
        image.GetPointData().AddArray(array)
        writer = vtkXMLImageDataWriter()
        writer.SetFileName(os.path.join(SCRATCH, f'blob_{k}.vti'))
        writer.SetInputData(image)
        writer.SetDataModeToBinary()
        writer.Write()
        entries.append(f'    <DataSet timestep="{t!r}" part="0" file="blob_{k}.vti"/>')
    pvd = os.path.join(SCRATCH, 'blob.pvd')
    with open(pvd, 'w') as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n'
                '  <Collection>\n' + '\n'.join(entries) + '\n  </Collection>\n</VTKFile>\n')
    return pvd


def example_time():
    """A .pvd series: the sampler re-samples at each time the animation asks for."""
    times = [0.0, 1.0, 2.0, 3.0]

    def centre(t):
        return np.array([0.3 + 0.1 * t, 0.5, 0.5])

    reader = OpenDataFile(write_time_series(times, centre))
    n = 50000
    sampler = MetropolisPointSampler(Input=reader, Scalars=['POINTS', 'Blob'], NumberOfPoints=n)
    xray = ParticleImageAccumulator(Input=OutputPort(sampler, 0), Source=OutputPort(sampler, 1),
                                    RenderingModel='XRay')
    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    print(f'  {reader.GetXMLName()} time steps {list(reader.TimestepValues)}; the sampler '
          f'reports {time_steps(sampler)}, the accumulator {time_steps(xray)}')
    check(time_steps(sampler) == times == time_steps(xray), 'TIME_STEPS pass through')
    # Play the animation step by step, as the GUI's VCR controls do; each update asks the
    # pipeline for the scene's time (a view does the same with its ViewTime).
    keeper = GetTimeKeeper()                # its Time follows the scene (GoToNext, Play)
    scene.GoToFirst()
    seen = []
    while True:
        t = keeper.Time
        cloud = data(sampler, time=t)
        stamp = cloud.GetInformation().Get(vtkDataObject.DATA_TIME_STEP())
        mean = vtk_to_numpy(cloud.GetPoints().GetData()).mean(axis=0)
        image = data(xray, time=t)
        count = vtk_to_numpy(image.GetPointData().GetArray('Count'))
        w = image.GetDimensions()[0]
        u = image.GetOrigin()[0] + image.GetSpacing()[0] * (np.arange(count.size) % w)
        print(f'  t = {t}: cloud stamped {stamp}, mean x {mean[0]:.4f} (blob centre '
              f'{centre(t)[0]:.2f}), X-ray centroid x {float((count * u).sum() / count.sum()):.4f}'
              f', TotalMass {field(cloud, "TotalMass")[0]:.6f}')
        check(stamp == t and abs(mean[0] - centre(t)[0]) < 0.01, f't = {t}: follows the blob')
        seen.append(t)
        if t >= times[-1] or len(seen) > len(times):
            break
        scene.GoToNext()
    check(seen == times, f'the scene visits {seen}')
    print(f'  set-ups over the run: {set_ups(sampler)} (one per time step)')
    if os.environ.get('DISPLAY'):
        # With a display (or under xvfb-run): the X-ray image in a render view, one frame
        # per time step.
        view = CreateRenderView(ViewSize=[160, 160])
        Show(xray, view)
        view.ResetCamera()
        SaveAnimation(os.path.join(SCRATCH, 'frame.png'), view, ImageResolution=[160, 160])
        frames = sorted(f for f in os.listdir(SCRATCH) if f.startswith('frame'))
        distinct = len({open(os.path.join(SCRATCH, f), 'rb').read() for f in frames})
        print(f'  SaveAnimation wrote {len(frames)} frames, {distinct} distinct')
        check(len(frames) == len(times) == distinct, 'one frame per time step')
        Delete(view)
    for proxy in (xray, sampler, reader):
        Delete(proxy)


EXAMPLES = [('multiblock', example_multiblock), ('exodus', example_exodus),
            ('amr', example_amr), ('time', example_time)]

try:
    for word, example in EXAMPLES:
        if args.examples and word not in args.examples:
            continue
        print(f'[{word}] {example.__doc__}')
        start = time.time()
        example()
        print(f'  ({time.time() - start:.1f} s)')
finally:
    shutil.rmtree(SCRATCH, ignore_errors=True)
if FAILURES:
    print(f'{len(FAILURES)} check(s) failed')
    sys.exit(1)
print('all examples ran as documented')
