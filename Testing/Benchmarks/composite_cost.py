"""Composite cost (Docs/PERFORMANCE.md): one fresh process per run: tornado 256^3 (VelocityMagnitude, funnel), 10M points, either as one
image ('single') or cut into two ExtractSubset halves sharing the plane z = 127, grouped
with GroupDatasets ('composite'). Upstream updated first; then the sampler's execution is
timed. Memory: VmRSS before the sampler, VmHWM of the sampler's phase (peak reset through
/proc/self/clear_refs just before), and the process's ru_maxrss.

Checks (after the measurements; exit status 1 if any fails, at any size): the output is
one vtkPolyData of exactly the requested points; its TotalMass equals the mass computed
here independently (NumPy: each voxel's volume x the mean of rho = TF(scalar) at its 8
corners, exact for the trilinear density) to 2^-24 + 1e-9 relative (the sampler may keep
rho at the vertices as floats, each rounded by at most 2^-24; sums of ~1e7 doubles round
at ~1e-12); the time is positive and finite. Composite: each half's share of the points is
what the budget asks, N M_half / M by the independent masses, within the largest-remainder
rounding (< 1 point; the masses' tolerance moves it by < 2 x 6e-8 N more), counted by the points'
CompositeIndex and also reported in LeafNumberOfPoints; each half's LeafMass equals its
independent mass to the same tolerance; and every point lies inside its own half (z within the half's
slab, to 1e-6 of a cell: the output's float coordinates)."""
import argparse, json, math, resource, sys, time
p = argparse.ArgumentParser()
p.add_argument('--plugin', required=True)
p.add_argument('--mode', choices=('single', 'composite'), required=True)
p.add_argument('--dimension', type=int, default=256)
p.add_argument('--points', type=int, default=10000000)
p.add_argument('--threads', type=int, default=0)
a = p.parse_args()
from paraview.simple import *  # noqa
LoadPlugin(a.plugin, remote=False, ns=globals())

def status(key):
    for line in open('/proc/self/status'):
        if line.startswith(key + ':'):
            return int(line.split()[1]) * 1024
D = a.dimension
tornado = TornadoSource(Dimensions=[D] * 3)
m = (D - 1) // 2
if a.mode == 'single':
    volume = tornado
else:
    lower = ExtractSubset(Input=tornado, VOI=[0, D - 1, 0, D - 1, 0, m])
    upper = ExtractSubset(Input=tornado, VOI=[0, D - 1, 0, D - 1, m, D - 1])
    volume = GroupDatasets(Input=[lower, upper])
volume.UpdatePipeline()
FUNNEL = [0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0]
funnel = CreatePiecewiseFunction(Points=FUNNEL)
sampler = MetropolisPointSampler(Input=volume, Scalars=['POINTS', 'VelocityMagnitude'],
                                 TransferFunction=funnel, NumberOfPoints=a.points,
                                 NumberOfThreads=a.threads)
before = status('VmRSS')
with open('/proc/self/clear_refs', 'w') as f:
    f.write('5')
start = time.perf_counter()
sampler.UpdatePipeline()
seconds = time.perf_counter() - start
out = sampler.GetClientSideObject().GetOutputDataObject(0)
print('RESULT ' + json.dumps(dict(mode=a.mode, seconds=seconds, rss_before=before,
      hwm_sampler=status('VmHWM'), rss_after=status('VmRSS'),
      maxrss=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
      points=out.GetNumberOfPoints(), cls=out.GetClassName())), flush=True)

# ---- checks (after every measurement: they allocate) ----
import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
failures = []
TOLERANCE = 2.0 ** -24 + 1e-9  # relative, masses (see the docstring)


def check(ok, what):
    print(('ok   ' if ok else 'FAIL ') + what)
    if not ok:
        failures.append(what)


def field(name):
    array = out.GetFieldData().GetArray(name)
    return [array.GetComponent(i, 0) for i in range(array.GetNumberOfTuples())] if array else None


check(math.isfinite(seconds) and seconds > 0, f'sampler time {seconds:.4f} s positive and finite')
check(out.GetClassName() == 'vtkPolyData' and out.GetNumberOfPoints() == a.points,
      f'{out.GetClassName()} of {out.GetNumberOfPoints()} points; asked {a.points}')
# The independent masses: rho at the vertices (the funnel, piecewise linear, clamped beyond
# its nodes as vtkPiecewiseFunction clamps by default), each voxel's corner mean x volume.
grid = tornado.GetClientSideObject().GetOutputDataObject(0)
spacing = grid.GetSpacing()
scalar = vtk_to_numpy(grid.GetPointData().GetArray('VelocityMagnitude')).astype(np.float64)
rho = np.interp(scalar, FUNNEL[0::4], FUNNEL[1::4]).reshape(D, D, D)  # [z][y][x]
del scalar
corners = sum(rho[dz:D - 1 + dz, dy:D - 1 + dy, dx:D - 1 + dx]
              for dz in (0, 1) for dy in (0, 1) for dx in (0, 1)) / 8.0
del rho
layer = corners.sum(axis=(1, 2)) * (spacing[0] * spacing[1] * spacing[2])  # per z-layer of voxels
del corners
mass = float(layer.sum())
total = field('TotalMass')
check(total is not None and abs(total[0] - mass) <= TOLERANCE * mass,
      f'TotalMass {total and total[0]!r} equals the independent mass {mass!r} to {TOLERANCE:.2e}')
if a.mode == 'composite' and out.GetNumberOfPoints() > 0:
    halves = [float(layer[:m].sum()), float(layer[m:].sum())]
    leaf_mass = field('LeafMass') or []
    leaf_points = field('LeafNumberOfPoints') or []
    index = out.GetPointData().GetArray('CompositeIndex')
    z = vtk_to_numpy(out.GetPoints().GetData())[:, 2]
    ids = vtk_to_numpy(index) if index else None
    check(len(leaf_mass) == 2 and ids is not None and len(np.unique(ids)) == 2,
          f'two leaves reported ({len(leaf_mass)}) and named by CompositeIndex')
    if len(leaf_mass) == 2 and ids is not None and len(np.unique(ids)) == 2:
        flat = field('LeafCompositeIndex')
        origin = grid.GetOrigin()[2]
        slabs = [(origin, origin + m * spacing[2]), (origin + m * spacing[2], origin + (D - 1) * spacing[2])]
        pad = 1e-6 * spacing[2]
        for h, name in enumerate(('lower', 'upper')):
            want = a.points * halves[h] / mass
            mine = ids == flat[h]
            got = int(mine.sum())
            check(abs(got - want) < 1 + 2 * TOLERANCE * a.points and got == leaf_points[h],
                  f'{name} half: {got} points by CompositeIndex ({leaf_points[h]:.0f} reported), '
                  f'N M_half / M = {want:.3f}')
            check(abs(leaf_mass[h] - halves[h]) <= TOLERANCE * mass,
                  f'{name} half: LeafMass {leaf_mass[h]!r} equals the independent {halves[h]!r} to {TOLERANCE:.2e} of M')
            inside = bool(np.all((z[mine] >= slabs[h][0] - pad) & (z[mine] <= slabs[h][1] + pad)))
            check(inside, f'{name} half: every point inside z in [{slabs[h][0]}, {slabs[h][1]}]')
if failures:
    print(f'FAILED ({len(failures)})')
    sys.exit(1)
print('All checks passed.')
