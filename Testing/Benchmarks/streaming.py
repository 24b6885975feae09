"""Streamed sampling: time and peak memory against NumberOfPasses, side by side in one run.

Each configuration runs in a fresh pvpython process (peak resident memory is per process):
the tornado (D^3, default transfer function), N points, the accumulator's NumberOfPasses
K, one model; it reports the seconds of the accumulator's update (sampling plus
accumulation), the process's peak resident memory, the points one pass holds, and checks
that the image equals the one-pass image of the same process when --check is given.

    pvpython Testing/Benchmarks/streaming.py --plugin build/.../MetropolisSampling.so
"""
import argparse
import csv
import json
import os
import resource
import shutil
import subprocess
import sys
import time

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument('--plugin', required=True, help='path of MetropolisSampling.so')
parser.add_argument('--dimension', type=int, default=256)
parser.add_argument('--csv', default=os.path.join(os.path.dirname(__file__), 'streaming.csv'))
parser.add_argument('--configurations', default='10e6:1,10e6:10,80e6:1,80e6:8,80e6:80,320e6:32',
                    help='comma-separated N:K pairs')
parser.add_argument('--model', default='XRay')
parser.add_argument('--one', help=argparse.SUPPRESS)
args = parser.parse_args()


def one(n, passes):
    from paraview.simple import LoadPlugin, CreatePiecewiseFunction, OutputPort
    ns = globals()
    LoadPlugin(args.plugin, remote=False, ns=ns)
    tornado = ns['TornadoSource'](Dimensions=[args.dimension] * 3)
    tornado.UpdatePipeline()
    funnel = CreatePiecewiseFunction(Points=[0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0,
                                             0.32, 1.0, 0.5, 0.0])
    sampler = ns['MetropolisPointSampler'](Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                           TransferFunction=funnel, NumberOfPoints=n)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    image = ns['ParticleImageAccumulator'](Input=OutputPort(sampler, 0), Source=OutputPort(sampler, 1),
                                           RenderingModel=args.model, NumberOfPasses=passes)
    start = time.perf_counter()
    image.UpdatePipeline()
    seconds = time.perf_counter() - start
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    output = image.GetClientSideObject().GetOutput()
    fd = output.GetFieldData()
    estimate = output.GetPointData().GetArray('Estimate')
    return dict(points=n, passes=passes, seconds=seconds,
                peak_rss_gb=peak * 1024 / 1e9, grid_rss_gb=before * 1024 / 1e9,
                points_per_pass=n // passes,
                counted=fd.GetArray('NumberOfPoints').GetValue(0),
                # the image itself, to check that K passes give the one-pass image
                estimate_sum=sum(estimate.GetValue(i) for i in range(estimate.GetNumberOfTuples())))


if args.one:
    n, k = args.one.split(':')
    print('RESULT ' + json.dumps(one(int(float(n)), int(k))))
    sys.exit(0)

rows = []
failures = []
images = {}
print(f'tornado {args.dimension}^3, {args.model}, grid z_max; each row a fresh process')
print('points | passes | points per pass | seconds | peak RSS GB | RSS before sampling GB | ratio to K=1 time')
first = {}
for item in args.configurations.split(','):
    n, k = item.split(':')
    command = [shutil.which('pvpython') or 'pvpython', __file__, '--plugin', args.plugin, '--dimension',
               str(args.dimension), '--model', args.model, '--one', item]
    out = subprocess.run(command, capture_output=True, text=True)
    line = [x for x in out.stdout.splitlines() if x.startswith('RESULT ')]
    if not line or out.returncode != 0:
        print(f'{item}: failed\n{out.stdout[-2000:]}\n{out.stderr[-2000:]}')
        failures.append(f'{item}: no result (exit status {out.returncode})')
        continue
    r = json.loads(line[0][7:])
    if r['counted'] != r['points']:
        failures.append(f'{item}: the image counted {r["counted"]} of {r["points"]} points')
    # The same points in K passes are the one-pass image (equal to rounding).
    same = images.setdefault(r['points'], r['estimate_sum'])
    if abs(r['estimate_sum'] - same) > 1e-9 * abs(same):
        failures.append(f'{item}: the streamed image differs from the first of its points '
                        f'({r["estimate_sum"]} vs {same})')
    first.setdefault(r['points'], r['seconds'] if r['passes'] == 1 else None)
    base = first.get(r['points'])
    ratio = f'{r["seconds"] / base:.2f}' if base else '-'
    print(f'{r["points"]:>11,} | {r["passes"]:>4} | {r["points_per_pass"]:>11,} | '
          f'{r["seconds"]:7.2f} | {r["peak_rss_gb"]:6.2f} | {r["grid_rss_gb"]:6.2f} | {ratio}')
    rows.append(r)
if rows:
    with open(args.csv, 'w', newline='') as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        writer.writeheader()
        writer.writerows(rows)
    print('wrote', args.csv)
if failures:
    print('FAILED:\n  ' + '\n  '.join(failures))
    sys.exit(1)
