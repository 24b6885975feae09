"""Sampling and rendering throughput, side by side in one run, written as a table and CSV.

- Regular grids (the tornado, D^3 for D in --sizes): the sampler's set-up (N = 1000) and
  N = --points points on all cores and on one thread; the chains' throughput is
  (N - 1000) / (t_N - t_setup), per core.
- Tetrahedral meshes (the tornado tetrahedralised, 5 tetrahedra per voxel; 26^3, 56^3, 80^3,
  128^3 points: 78k to 10.2M cells): the same, on the tetrahedral fast path.
- Mixed cells (the tornado at --mixed-size clipped by an oblique plane: hexahedra, wedges,
  pyramids and tetrahedra in one unstructured grid): the general path (cell locator).
- The paper's Table 1 settings: tornado 256^3 with 10M points, and a 301x324x56 volume
  (the lobster's size; the tornado's field) with 5M, each with the three models.
- Re-projection: accumulating an existing cloud from a new view.

    pvpython Docs/benchmarks/performance.py --plugin build/.../MetropolisSampling.so
"""
import argparse
import csv
import os
import time

from paraview.simple import *  # noqa: F401,F403

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument('--plugin', required=True, help='path of MetropolisSampling.so')
parser.add_argument('--sizes', type=int, nargs='+', default=[64, 128, 256, 512])
parser.add_argument('--tetra-sizes', type=int, nargs='+', default=[26, 56, 80, 128])
parser.add_argument('--mixed-size', type=int, default=56)
parser.add_argument('--no-table1', action='store_true',
                    help='skip the Table 1 settings and re-projection (a quick run)')
parser.add_argument('--points', type=int, default=10000000)
parser.add_argument('--csv', default=os.path.join(os.path.dirname(__file__), 'performance.csv'))
args = parser.parse_args()
LoadPlugin(args.plugin, remote=False, ns=globals())

FUNNEL = [0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0]
cores = os.cpu_count()
rows = []


def best_of(proxy, repeats=2):
    vtk_object = proxy.GetClientSideObject()
    vtk_object.Update()
    best = float('inf')
    for _ in range(repeats):
        vtk_object.Modified()
        start = time.perf_counter()
        vtk_object.Update()
        best = min(best, time.perf_counter() - start)
    return best


def sample(source, n, threads=0, **extra):
    sampler = MetropolisPointSampler(Input=source, Scalars=['POINTS', 'VelocityMagnitude'],
                                     TransferFunction=CreatePiecewiseFunction(Points=FUNNEL),
                                     NumberOfPoints=n, NumberOfThreads=threads, **extra)
    return sampler, best_of(sampler)


def throughput(kind, size, source, cells):
    _, setup = sample(source, 1000)
    for threads in (0, 1):
        sampler, seconds = sample(source, args.points, threads)
        used = cores if threads == 0 else 1
        chains = (args.points - 1000) / max(1e-9, seconds - setup)
        rows.append(dict(kind=kind, size=size, cells=cells, threads=used, points=args.points,
                         setup_s=round(setup, 3), total_s=round(seconds, 3),
                         points_per_s=round(args.points / seconds),
                         chain_points_per_s_per_core=round(chains / used)))
        print(f'{kind:10} {size:>10} {cells:>10} cells  {used} thread(s): set-up {setup:6.3f} s, '
              f'{args.points} points {seconds:6.3f} s, chains {chains / used / 1e6:5.2f} M points/s/core',
              flush=True)
        Delete(sampler)


for d in args.sizes:
    tornado = TornadoSource(Dimensions=[d] * 3)
    tornado.UpdatePipeline()
    throughput('regular', f'{d}^3', tornado, (d - 1) ** 3)
    Delete(tornado)

for d in args.tetra_sizes:
    tornado = TornadoSource(Dimensions=[d] * 3)
    tets = Tetrahedralize(Input=tornado)
    tets.UpdatePipeline()
    cells = tets.GetDataInformation().GetNumberOfCells()
    throughput('tetrahedra', f'{d}^3 points x 5', tets, cells)
    Delete(tets)
    Delete(tornado)

if args.mixed_size:
    d = args.mixed_size
    tornado = TornadoSource(Dimensions=[d] * 3)
    mixed = Clip(Input=tornado, ClipType='Plane')
    mixed.ClipType.Origin = [0.4 * (d - 1)] * 3
    mixed.ClipType.Normal = [1.0, 0.6, 0.3]
    mixed.UpdatePipeline()
    cells = mixed.GetDataInformation().GetNumberOfCells()
    throughput('mixed', f'{d}^3 clipped', mixed, cells)
    Delete(mixed)
    Delete(tornado)

print()
PAPER = {'tornado 256x256x256': (10000000, [256, 256, 256], (7.8, 8.0, 8.7)),
         'lobster-sized 301x324x56': (5000000, [301, 324, 56], (3.2, 3.3, 3.5))}
for name, (n, dims, paper) in ({} if args.no_table1 else PAPER).items():
    tornado = TornadoSource(Dimensions=dims)
    tornado.UpdatePipeline()
    sampler, seconds = sample(tornado, n)
    for model, published in zip(('XRay', 'Illuminant', 'AttenuatedIlluminant'), paper):
        image = ParticleImageAccumulator(Input=OutputPort(sampler, 0), Source=OutputPort(sampler, 1),
                                         RenderingModel=model)
        accumulate = best_of(image, 3)
        rows.append(dict(kind='table1', size=name, cells=(dims[0] - 1) * (dims[1] - 1) * (dims[2] - 1),
                         threads=cores, points=n, setup_s='', total_s=round(seconds + accumulate, 3),
                         points_per_s=round(n / (seconds + accumulate)),
                         chain_points_per_s_per_core='', model=model, paper_s=published,
                         accumulate_s=round(accumulate, 3)))
        print(f'{name:26} {model:21} sampling {seconds:5.2f} s + image {accumulate:5.3f} s = '
              f'{seconds + accumulate:5.2f} s   paper {published} s   ratio {published / (seconds + accumulate):4.1f}x',
              flush=True)
        Delete(image)
    if name.startswith('tornado'):
        view = ParticleImageAccumulator(Input=sampler, RenderingModel='XRay',
                                        ViewDirection=[1, 1, -1], ViewUp=[0, 0, 1])
        seconds = best_of(view, 3)
        rows.append(dict(kind='reprojection', size=name, cells='', threads=1, points=n,
                         total_s=round(seconds, 3), points_per_s=round(n / seconds)))
        print(f'{name:26} re-projection from a new view (X-ray): {seconds:.3f} s, '
              f'{n / seconds / 1e6:.0f} M points/s', flush=True)
        Delete(view)
    Delete(sampler)
    Delete(tornado)

fields = ['kind', 'size', 'cells', 'threads', 'points', 'setup_s', 'total_s', 'points_per_s',
          'chain_points_per_s_per_core', 'model', 'accumulate_s', 'paper_s']
with open(args.csv, 'w', newline='') as f:
    writer = csv.DictWriter(f, fieldnames=fields)
    writer.writeheader()
    for row in rows:
        writer.writerow(row)
print(f'\nwrote {args.csv}')
