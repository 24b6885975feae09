"""Sampling and rendering throughput, side by side in one run, written as a table and CSV.

- Regular grids (the tornado, D^3 for D in --sizes): the sampler's set-up (a fresh
  sampler's first execution with N = 1000) and the chains with N = --points points (a
  re-execution, which keeps the set-up), each on all cores and on one thread; the chains'
  throughput is N / t_chains, per core, and the end-to-end total is t_setup + t_chains.
  Each time is the best of --repeats executions.
- Tetrahedral meshes (the tornado tetrahedralised, 5 tetrahedra per voxel; 26^3, 56^3, 80^3,
  128^3 points: 78k to 10.2M cells): the same, on the tetrahedral fast path.
- Mixed cells (the tornado at --mixed-size clipped by an oblique plane: hexahedra, wedges,
  pyramids and tetrahedra in one unstructured grid): the general path (cell locator), with
  --mixed-points points (default --points).
- The paper's Table 1 settings: tornado 256^3 with 10M points, and a 301x324x56 volume
  (the lobster's size; the tornado's field) with 5M, each with the three models
  (--table1-scale s: sides x s, points x s^3, for a quick run of the same path).
- Re-projection: accumulating an existing cloud from a new view.

Checks (the program exits with status 1 after writing its CSV if any fails, so the same
checks hold at full size and in the ctest smoke run):
- every configuration ran (an exception in one is reported and the others still run);
- every sampler output holds exactly the requested number of points (N and the N = 1000
  set-up run), all of them inside the input's bounds;
- every image (Table 1, re-projection) counted all N points, its Estimate is finite and
  non-negative everywhere and positive somewhere (the funnel's mass projects into it);
- every time is positive and finite, and the chains' time t_N - t_setup is positive, so
  that every rate is finite and positive (if the set-up's time is not below N's, the
  chains' rate measures timing noise: raise --points).

    pvpython Testing/Benchmarks/performance.py --plugin build/.../MetropolisSampling.so
"""
import argparse
import csv
import math
import os
import sys
import time
import traceback

from paraview.simple import *  # noqa: F401,F403

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument('--plugin', required=True, help='path of MetropolisSampling.so')
parser.add_argument('--sizes', type=int, nargs='*', default=[64, 128, 256, 512])
parser.add_argument('--tetra-sizes', type=int, nargs='*', default=[26, 56, 80, 128])
parser.add_argument('--mixed-size', type=int, default=56)
parser.add_argument('--no-table1', action='store_true',
                    help='skip the Table 1 settings and re-projection (a quick run)')
parser.add_argument('--points', type=int, default=10000000)
parser.add_argument('--mixed-points', type=int, default=None,
                    help='points for the mixed-cell grid (default --points; its general path is slow)')
parser.add_argument('--repeats', type=int, default=2,
                    help='timed executions per measurement after a warm-up (the best is kept)')
parser.add_argument('--table1-scale', type=float, default=1.0,
                    help='scale the Table 1 volumes\' sides by this factor and their points by '
                         'its cube (a quick run of the same code path)')
parser.add_argument('--csv', default=os.path.join(os.path.dirname(__file__), 'performance.csv'))
args = parser.parse_args()
LoadPlugin(args.plugin, remote=False, ns=globals())

FUNNEL = [0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0]
cores = os.cpu_count()
rows = []
failures = []


def check(ok, what):
    if not ok:
        print(f'FAILED: {what}', flush=True)
        failures.append(what)
    return ok


def positive_time(seconds, what):
    return check(math.isfinite(seconds) and seconds > 0, f'{what}: time {seconds} s is not positive and finite')


def rate(count, seconds):
    """count / seconds, rounded; NaN where seconds is not positive (a failed check)."""
    return round(count / seconds) if seconds > 0 and math.isfinite(count / seconds) else float('nan')


def first_execution(source, n, threads, what, repeats=None):
    """The best of fresh samplers' first executions with n points: the set-up plus n points
    (a sampler keeps its set-up between executions, so only a new one builds it again)."""
    best = float('inf')
    for _ in range(repeats or args.repeats):
        sampler = MetropolisPointSampler(Input=source, Scalars=['POINTS', 'VelocityMagnitude'],
                                         TransferFunction=CreatePiecewiseFunction(Points=FUNNEL),
                                         NumberOfPoints=n, NumberOfThreads=threads)
        start = time.perf_counter()
        sampler.GetClientSideObject().Update()
        best = min(best, time.perf_counter() - start)
        check_points(sampler, n, source, f'{what} N={n} threads={threads} (first execution)')
        Delete(sampler)
    positive_time(best, f'{what} N={n} threads={threads} (first execution)')
    return best


def best_of(proxy, repeats=None):
    vtk_object = proxy.GetClientSideObject()
    vtk_object.Update()
    best = float('inf')
    for _ in range(repeats or args.repeats):
        vtk_object.Modified()
        start = time.perf_counter()
        vtk_object.Update()
        best = min(best, time.perf_counter() - start)
    return best


def check_points(sampler, n, source, what):
    """The sampler's output: exactly n points, all inside the input's bounds."""
    output = sampler.GetClientSideObject().GetOutputDataObject(0)
    got = output.GetNumberOfPoints() if output else -1
    if not check(got == n, f'{what}: the sampler produced {got} of {n} points'):
        return
    lo_hi = output.GetBounds()
    box = source.GetDataInformation().GetBounds()
    pad = 1e-6 * max(box[1] - box[0], box[3] - box[2], box[5] - box[4])
    inside = all(box[2 * a] - pad <= lo_hi[2 * a] and lo_hi[2 * a + 1] <= box[2 * a + 1] + pad
                 for a in range(3))
    check(inside, f'{what}: points outside the input ({lo_hi} vs {box})')


def check_image(image, n, what):
    """An accumulator's image: all n points counted, Estimate finite, >= 0, not all zero."""
    output = image.GetClientSideObject().GetOutputDataObject(0)
    fd = output.GetFieldData().GetArray('NumberOfPoints') if output else None
    counted = fd.GetValue(0) if fd else -1
    check(counted == n, f'{what}: the image counted {counted} of {n} points')
    estimate = output.GetPointData().GetArray('Estimate') if output else None
    if not check(estimate is not None and estimate.GetNumberOfTuples() > 0, f'{what}: no Estimate image'):
        return
    values = [estimate.GetValue(i) for i in range(estimate.GetNumberOfTuples())]
    check(all(math.isfinite(v) and v >= 0 for v in values),
          f'{what}: the Estimate image holds negative or non-finite values')
    check(max(values) > 0, f'{what}: the Estimate image is empty (all zero)')


def sample(source, n, threads=0, what='', **extra):
    sampler = MetropolisPointSampler(Input=source, Scalars=['POINTS', 'VelocityMagnitude'],
                                     TransferFunction=CreatePiecewiseFunction(Points=FUNNEL),
                                     NumberOfPoints=n, NumberOfThreads=threads, **extra)
    seconds = best_of(sampler)
    check_points(sampler, n, source, f'{what} N={n} threads={threads}')
    positive_time(seconds, f'{what} N={n} threads={threads}')
    return sampler, seconds


def throughput(kind, size, source, cells, points=None):
    points = points or args.points
    for threads in (0, 1):
        # The set-up: a fresh sampler's first execution with N = 1000, on the same threads.
        setup = first_execution(source, 1000, threads, f'{kind} {size}')
        # The chains alone: re-executions of one sampler keep its set-up (only the chains'
        # knobs change nothing it depends on), so best_of times the chains with N points.
        sampler, chain_seconds = sample(source, points, threads, f'{kind} {size}')
        used = cores if threads == 0 else 1
        seconds = setup + chain_seconds   # end to end: set-up plus chains
        chains = points / chain_seconds
        rows.append(dict(kind=kind, size=size, cells=cells, threads=used, points=points,
                         setup_s=round(setup, 6), total_s=round(seconds, 6),
                         points_per_s=rate(points, seconds),
                         chain_points_per_s_per_core=rate(chains, used)))
        print(f'{kind:10} {size:>10} {cells:>10} cells  {used} thread(s): set-up {setup:6.3f} s, '
              f'{points} points {seconds:6.3f} s, chains {chains / used / 1e6:5.2f} M points/s/core',
              flush=True)
        Delete(sampler)


def configuration(what, run):
    """Runs one configuration; an exception fails the benchmark but not the others."""
    try:
        run()
    except Exception:  # noqa: BLE001 -- reported, and the exit status says so
        traceback.print_exc()
        check(False, f'{what}: raised {sys.exc_info()[1]!r}')


def regular(d):
    tornado = TornadoSource(Dimensions=[d] * 3)
    tornado.UpdatePipeline()
    throughput('regular', f'{d}^3', tornado, (d - 1) ** 3)
    Delete(tornado)


def tetrahedra(d):
    tornado = TornadoSource(Dimensions=[d] * 3)
    tets = Tetrahedralize(Input=tornado)
    tets.UpdatePipeline()
    cells = tets.GetDataInformation().GetNumberOfCells()
    check(cells == 5 * (d - 1) ** 3, f'tetrahedra {d}^3: {cells} cells, not 5 per voxel')
    throughput('tetrahedra', f'{d}^3 points x 5', tets, cells)
    Delete(tets)
    Delete(tornado)


def mixed_cells(d):
    tornado = TornadoSource(Dimensions=[d] * 3)
    mixed = Clip(Input=tornado, ClipType='Plane')
    mixed.ClipType.Origin = [0.4 * (d - 1)] * 3
    mixed.ClipType.Normal = [1.0, 0.6, 0.3]
    mixed.UpdatePipeline()
    cells = mixed.GetDataInformation().GetNumberOfCells()
    throughput('mixed', f'{d}^3 clipped', mixed, cells, args.mixed_points)
    Delete(mixed)
    Delete(tornado)


for d in args.sizes:
    configuration(f'regular {d}^3', lambda: regular(d))
for d in args.tetra_sizes:
    configuration(f'tetrahedra {d}^3', lambda: tetrahedra(d))
if args.mixed_size:
    configuration(f'mixed {args.mixed_size}^3', lambda: mixed_cells(args.mixed_size))

print()
PAPER = {'tornado 256x256x256': (10000000, [256, 256, 256], (7.8, 8.0, 8.7)),
         'lobster-sized 301x324x56': (5000000, [301, 324, 56], (3.2, 3.3, 3.5))}


def table1(name, n, dims, paper):
    if args.table1_scale != 1.0:
        dims = [max(8, round(x * args.table1_scale)) for x in dims]
        n = max(1000, round(n * args.table1_scale ** 3))
        name = f'{name.split()[0]} {dims[0]}x{dims[1]}x{dims[2]} (scaled)'
    tornado = TornadoSource(Dimensions=dims)
    tornado.UpdatePipeline()
    sampler, seconds = sample(tornado, n, what=name)
    for model, published in zip(('XRay', 'Illuminant', 'AttenuatedIlluminant'), paper):
        image = ParticleImageAccumulator(Input=OutputPort(sampler, 0), Source=OutputPort(sampler, 1),
                                         RenderingModel=model)
        accumulate = best_of(image, 3)
        check_image(image, n, f'{name} {model}')
        positive_time(accumulate, f'{name} {model} image')
        rows.append(dict(kind='table1', size=name, cells=(dims[0] - 1) * (dims[1] - 1) * (dims[2] - 1),
                         threads=cores, points=n, setup_s='', total_s=round(seconds + accumulate, 6),
                         points_per_s=rate(n, seconds + accumulate),
                         chain_points_per_s_per_core='', model=model, paper_s=published,
                         accumulate_s=round(accumulate, 6)))
        print(f'{name:26} {model:21} sampling {seconds:5.2f} s + image {accumulate:5.3f} s = '
              f'{seconds + accumulate:5.2f} s   paper {published} s   ratio {published / (seconds + accumulate):4.1f}x',
              flush=True)
        Delete(image)
    if name.startswith('tornado'):
        view = ParticleImageAccumulator(Input=sampler, RenderingModel='XRay',
                                        ViewDirection=[1, 1, -1], ViewUp=[0, 0, 1])
        seconds = best_of(view, 3)
        check_image(view, n, f'{name} re-projection')
        positive_time(seconds, f'{name} re-projection')
        rows.append(dict(kind='reprojection', size=name, cells='', threads=1, points=n,
                         total_s=round(seconds, 6), points_per_s=rate(n, seconds)))
        print(f'{name:26} re-projection from a new view (X-ray): {seconds:.3f} s, '
              f'{rate(n, seconds) / 1e6:.0f} M points/s', flush=True)
        Delete(view)
    Delete(sampler)
    Delete(tornado)


for name, (n, dims, paper) in ({} if args.no_table1 else PAPER).items():
    configuration(name, lambda: table1(name, n, dims, paper))

# Every rate finite and positive (NaN where the chains' time was not positive: failed above).
for row in rows:
    for key in ('points_per_s', 'chain_points_per_s_per_core'):
        value = row.get(key, '')
        if value != '':
            check(math.isfinite(value) and value > 0,
                  f"{row['kind']} {row['size']} threads={row['threads']}: {key} = {value}")

fields = ['kind', 'size', 'cells', 'threads', 'points', 'setup_s', 'total_s', 'points_per_s',
          'chain_points_per_s_per_core', 'model', 'accumulate_s', 'paper_s']
with open(args.csv, 'w', newline='') as f:
    writer = csv.DictWriter(f, fieldnames=fields)
    writer.writeheader()
    for row in rows:
        writer.writerow(row)
print(f'\nwrote {args.csv}')
configurations = len(args.sizes) + len(args.tetra_sizes) + bool(args.mixed_size)
expected = 2 * configurations + (0 if args.no_table1 else 3 * len(PAPER) + 1)
check(len(rows) == expected, f'{len(rows)} rows written, {expected} expected')
if failures:
    print(f'FAILED ({len(failures)}):\n  ' + '\n  '.join(failures))
    sys.exit(1)
print('All checks passed.')
