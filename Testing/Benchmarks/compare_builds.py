"""Two builds of the plugin side by side: the sampler's chain throughput, as ratios.

For a change to the sampling core (a memory layout, say): each configuration runs in
fresh pvpython processes, build A and build B alternating, --repeat times each, and the
best time of each is kept; the ratio B / A is what to read (the machine is shared). The
sampler runs twice per process and the second (warm) execution is timed; "chains" is the
throughput beyond the set-up, as in performance.py: (N - 1000) / (t_N - t_1000).

    pvpython Testing/Benchmarks/compare_builds.py --a old/MetropolisSampling.so --b new/MetropolisSampling.so
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument('--a', required=True, help='plugin of build A (the reference)')
parser.add_argument('--b', required=True, help='plugin of build B')
parser.add_argument('--points', type=int, default=10000000)
parser.add_argument('--threads', type=int, default=1)
parser.add_argument('--repeat', type=int, default=3)
parser.add_argument('--grids', default='regular:64,regular:256,regular:512,tetrahedra:56')
parser.add_argument('--method', default='Automatic', help='SamplingMethod: Metropolis, Independent or Automatic')
parser.add_argument('--one', help=argparse.SUPPRESS)
args = parser.parse_args()


def measure(plugin, kind, d):
    from paraview.simple import LoadPlugin, CreatePiecewiseFunction, Tetrahedralize, Delete
    ns = globals()
    LoadPlugin(plugin, remote=False, ns=ns)
    source = ns['TornadoSource'](Dimensions=[d] * 3)
    if kind == 'tetrahedra':
        source = Tetrahedralize(Input=source)
    source.UpdatePipeline()
    funnel = CreatePiecewiseFunction(Points=[0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0,
                                             0.32, 1.0, 0.5, 0.0])
    times = {}
    for n in (1000, args.points):
        sampler = ns['MetropolisPointSampler'](Input=source, Scalars=['POINTS', 'VelocityMagnitude'],
                                               TransferFunction=funnel, NumberOfPoints=n,
                                               NumberOfThreads=args.threads,
                                               SamplingMethod=args.method)
        vtk_object = sampler.GetClientSideObject()
        vtk_object.Update()
        vtk_object.Modified()
        start = time.perf_counter()
        vtk_object.Update()
        times[n] = time.perf_counter() - start
        Delete(sampler)
    return times


if args.one:
    plugin, kind, d = args.one.split('|')
    print('RESULT ' + json.dumps(measure(plugin, kind, int(d))))
    sys.exit(0)

pvpython = shutil.which('pvpython') or 'pvpython'
print(f'{args.points} points, {args.threads} thread(s), {args.method}, best of {args.repeat}, '
      f'A = {args.a}, B = {args.b}')
print('grid | A: total s | B: total s | A: chains M/s/core | B: chains M/s/core | B / A throughput')
for item in args.grids.split(','):
    kind, d = item.split(':')
    best = {'a': None, 'b': None}
    for _ in range(args.repeat):
        for key, plugin in (('a', args.a), ('b', args.b)):
            env = dict(os.environ, LD_LIBRARY_PATH=os.path.dirname(os.path.abspath(plugin)))
            out = subprocess.run([pvpython, __file__, '--a', args.a, '--b', args.b, '--points',
                                  str(args.points), '--threads', str(args.threads),
                                  '--method', args.method,
                                  '--one', f'{plugin}|{kind}|{d}'],
                                 capture_output=True, text=True, env=env)
            line = [x for x in out.stdout.splitlines() if x.startswith('RESULT ')]
            if not line:
                sys.exit(f'{item} {key} failed:\n{out.stdout[-2000:]}\n{out.stderr[-2000:]}')
            t = {int(k): v for k, v in json.loads(line[0][7:]).items()}
            if best[key] is None or t[args.points] < best[key][args.points]:
                best[key] = t
    rate = {k: (args.points - 1000) / max(1e-9, v[args.points] - v[1000]) / args.threads / 1e6
            for k, v in best.items()}
    print(f'{kind} {d}^3 | {best["a"][args.points]:.3f} | {best["b"][args.points]:.3f} | '
          f'{rate["a"]:.2f} | {rate["b"]:.2f} | {rate["b"] / rate["a"]:.2f}', flush=True)
