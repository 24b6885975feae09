"""Real volumes: each sampling method's image error against exact iid draws at equal N, and its time.

Volumes (both subsampled by --stride with ExtractSubset):
- brain: the MRI of ../shared/data (T1, 197 x 233 x 189), transfer function 60:0, 90:1,
  140:0.2, 255:0 (as tetra_setup.py);
- segmented: labels built from the same MRI (uint8: 0 where T1 < 30, 1 for 30-70, 2 for
  70-110, 3 from 110), transfer function 1.5:0, 2:1, 2.5:0 (label 2 only): sharp edges;
- tornado (not real: the default scene, 256^3 / stride, VelocityMagnitude, the funnel
  0.2:0, 0.32:1), where the defaults were tuned.

A method's row names the method Automatic drew with, e.g. "Automatic>Independent".

Every SamplingMethod the plugin offers draws N points; one accumulator per rendering model
(XRay, Illuminant, AttenuatedIlluminant with AttenuationA 50; default view) makes its
Estimate image. The reference is the mean ref of k Independent images r_1..r_k (seeds
1..k, --reference-seeds); the pixels kept are those with ref >= 1/4 of ref's mean over its
positive pixels (tau.py uses the mean over all pixels; here the images have empty borders).
With e(x, y) = mean over kept pixels of ((x - y) / ref)^2:

- iid error at N, leave one out: e(r_i, mean of the others) = v (1 + 1/(k-1)) on average,
  so v = mean_i e(r_i, ref_-i) / (1 + 1/(k-1)) (the per-pixel sample variance of the r_i);
- a method's images x_j (seeds k+1..k+s, --seeds) against the full reference:
  e(x_j, ref) = err^2 + v / k, so err^2 = mean_j e(x_j, ref) - v / k and tau = err^2 / v,
  the factor of extra points the method needs for the iid image error.

Seconds (--rounds R, default 5): one sampler per method (set-up and pilots done), timed in R
interleaved rounds with a new Seed each, the median per method; with --rounds 0 the mean
over the tau runs' seeds (which includes a first run after NumberOfPoints changed).

The sd of Independent's tau (expected 1) comes from the pixels by the delta method, taking
them as independent; the run fails when it is off by more than 5 sd, or when a run returns
the wrong number of points or rebuilds its set-up. Seconds: the sampler's update for N
points on a kept set-up (the set-up, a first run of 1,000 points, apart; see --rounds).
Error per second against Metropolis: (tau_M t_M) / (tau t), above 1 when the method reaches
an image error sooner.

    pvpython Testing/Benchmarks/real_volumes.py --plugin build/.../MetropolisSampling.so
"""
import argparse
import csv
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument('--plugin', required=True, help='path of MetropolisSampling.so')
parser.add_argument('--data', default=os.path.join(HERE, '..', '..', '..', 'shared', 'data',
                                                   'mni_icbm152_t1_2009a.vti'))
parser.add_argument('--volumes', default='brain,segmented')
parser.add_argument('--stride', type=int, default=1)
parser.add_argument('--points', type=int, default=4000000)
parser.add_argument('--reference-seeds', type=int, default=8)
parser.add_argument('--seeds', type=int, default=2, help='seeds pooled per method')
parser.add_argument('--resolution', type=int, default=256)
parser.add_argument('--threads', type=int, default=2)
parser.add_argument('--rounds', type=int, default=5,
                    help='interleaved timing rounds (0: time the seeds of the tau runs)')
parser.add_argument('--csv', default=os.path.join(HERE, 'real_volumes.csv'))
args = parser.parse_args()
volumes = args.volumes.split(',')
if set(volumes) - {'brain', 'segmented', 'tornado'} or args.reference_seeds < 2 or args.seeds < 1:
    parser.error('--volumes takes brain, segmented and tornado; --reference-seeds >= 2, '
                 '--seeds >= 1')

from paraview.simple import (CreatePiecewiseFunction, Delete, ExtractSubset, LoadPlugin,
                             OutputPort, PVTrivialProducer, XMLImageDataReader)
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData

ns = globals()
LoadPlugin(args.plugin, remote=False, ns=ns)
N, K, S = args.points, args.reference_seeds, args.seeds
failures = []
drew = {}  # method -> the method it drew with (Automatic)


def function(pairs):
    return CreatePiecewiseFunction(Points=[v for x, y in pairs for v in (x, y, 0.5, 0.0)])


def volume(name, reader):
    """(the subsampled volume, its array, its transfer function)."""
    if name == 'brain':
        source, array, tf = reader, 'T1', [(60, 0), (90, 1), (140, 0.2), (255, 0)]
    elif name == 'tornado':
        source = ns['TornadoSource'](Dimensions=[256] * 3, GenerateVelocity=0)
        source.UpdatePipeline()
        subset = ExtractSubset(Input=source, VOI=list(source.GetDataInformation().GetExtent()),
                               SampleRateI=args.stride, SampleRateJ=args.stride,
                               SampleRateK=args.stride)
        return subset, 'VelocityMagnitude', function([(0.0, 0.0), (0.2, 0.0), (0.32, 1.0)])
    else:
        mri = reader.GetClientSideObject().GetOutput()
        t1 = numpy_support.vtk_to_numpy(mri.GetPointData().GetArray('T1'))
        labels = numpy_support.numpy_to_vtk(np.digitize(t1, [30, 70, 110]).astype(np.uint8))
        labels.SetName('Label')
        image = vtkImageData()
        image.CopyStructure(mri)
        image.GetPointData().SetScalars(labels)
        source = PVTrivialProducer()
        source.GetClientSideObject().SetOutput(image)
        array, tf = 'Label', [(1.5, 0), (2, 1), (2.5, 0)]
    subset = ExtractSubset(Input=source, VOI=list(reader.GetDataInformation().GetExtent()),
                           SampleRateI=args.stride, SampleRateJ=args.stride,
                           SampleRateK=args.stride)
    return subset, array, function(tf)


def run_method(label, method, subset, array, tf, seeds, models):
    """Sample with each seed: (set-up seconds, seconds per seed, {model: [Estimate per seed]})."""
    sampler = ns['MetropolisPointSampler'](Input=subset, Scalars=['POINTS', array],
                                           TransferFunction=tf, SamplingMethod=method,
                                           NumberOfThreads=args.threads, NumberOfPoints=1000)
    start = time.perf_counter()
    sampler.UpdatePipeline()
    setup = time.perf_counter() - start
    # AttenuationA (the default, 50) only acts on AttenuatedIlluminant.
    accumulators = {m: ns['ParticleImageAccumulator'](
        Input=sampler, Source=OutputPort(sampler, 1), RenderingModel=m, AttenuationA=50,
        Resolution=[args.resolution] * 2) for m in models}
    sampler.NumberOfPoints = N
    seconds, images = [], {m: [] for m in models}
    for seed in seeds:
        sampler.Seed = seed
        start = time.perf_counter()
        sampler.UpdatePipeline()
        seconds.append(time.perf_counter() - start)
        cloud = sampler.GetClientSideObject().GetOutputDataObject(0)
        points = cloud.GetNumberOfPoints()
        used = cloud.GetFieldData().GetAbstractArray('SamplingMethod')
        if used is not None and used.GetValue(0) != method:
            drew[method] = used.GetValue(0)
        if points != N:
            failures.append(f'{label} {method} seed {seed}: {points} points, not {N}')
        for m, accumulator in accumulators.items():
            accumulator.UpdatePipeline()
            image = accumulator.GetClientSideObject().GetOutput()
            estimate = image.GetPointData().GetArray('Estimate')
            images[m].append(numpy_support.vtk_to_numpy(estimate).astype(float))
    sampler.UpdatePropertyInformation()
    setups = sampler.GetPropertyValue('NumberOfSetUps')
    if setups != 1:
        failures.append(f'{label} {method}: {setups} set-ups (the timed runs rebuilt it)')
    for accumulator in accumulators.values():
        Delete(accumulator)
    Delete(sampler)
    return setup, seconds, images


def tau(reference, kept, images):
    """(iid variance v, err^2 / v, sd of it as if independent pixels) for images at N."""
    r = np.array(reference)[:, kept]
    ref = r.mean(axis=0)
    # Leave one out: r_i against the mean of the others, corrected by 1 + 1/(k-1).
    others = (r.sum(axis=0) - r) / (K - 1)
    b = (((r - others) / ref) ** 2).mean(axis=0) / (1 + 1 / (K - 1))
    a = (((np.array(images)[:, kept] - ref) / ref) ** 2).mean(axis=0)
    v = b.mean()
    t = (a.mean() - v / K) / v
    z = a - b / K - t * b  # delta method for a ratio of pixel means
    return v, t, z.std() / (np.sqrt(kept.sum()) * v)


reader = None
if {'brain', 'segmented'} & set(volumes):
    reader = XMLImageDataReader(FileName=[args.data])
    reader.UpdatePipeline()
probe = ns['MetropolisPointSampler'](Input=reader or ns['TornadoSource'](Dimensions=[8] * 3))
probe_image = ns['ParticleImageAccumulator'](Input=probe)
methods = list(probe.SamplingMethod.Available)
# The paper's three models: their pixels are means of points (the iid RMS below);
# EmissionAbsorption composites in depth order (its own benchmark: emission_absorption_mappers.py).
models = [m for m in probe_image.RenderingModel.Available if m != 'EmissionAbsorption']
Delete(probe_image)
Delete(probe)
if 'Independent' not in methods or 'Metropolis' not in methods:
    sys.exit(f'FAILED: SamplingMethod offers {methods}; Metropolis and Independent needed')
methods = ['Independent'] + [m for m in methods if m != 'Independent']
rows = []
begin = time.perf_counter()
print(f'{N} points, reference {K} Independent seeds, {S} seeds per method, {args.resolution}^2 '
      f'pixels, stride {args.stride}, {args.threads} threads; methods {methods}', flush=True)
own = list(range(K + 1, K + S + 1))
for label in volumes:
    drew.clear()
    subset, array, tf = volume(label, reader)
    subset.UpdatePipeline()
    dims = subset.GetClientSideObject().GetOutput().GetDimensions()
    results = {}
    for method in methods:
        seeds = list(range(1, K + 1)) + own if method == 'Independent' else own
        setup, seconds, images = run_method(label, method, subset, array, tf, seeds, models)
        results[method] = (setup, np.mean(seconds[-S:]), images)
        print(f'  {label} {method}: set-up {setup:.2f} s, {N} points {np.mean(seconds[-S:]):.2f} s '
              f'(runs {", ".join(f"{s:.2f}" for s in seconds)})', flush=True)
    if args.rounds > 0:
        # Shared machines drift by tens of percent between minutes: time the methods in
        # interleaved rounds (one sampler each, set-up and pilots done, a new Seed per round)
        # and take each method's median; the ratios of one round are the robust figure.
        samplers = {}
        for method in methods:
            sampler = ns['MetropolisPointSampler'](Input=subset, Scalars=['POINTS', array],
                                                   TransferFunction=tf, SamplingMethod=method,
                                                   NumberOfThreads=args.threads, NumberOfPoints=N)
            sampler.UpdatePipeline()
            samplers[method] = sampler
        timed = {m: [] for m in methods}
        for r in range(args.rounds):
            for method, sampler in samplers.items():
                sampler.Seed = 1000 + r
                start = time.perf_counter()
                sampler.UpdatePipeline()
                timed[method].append(time.perf_counter() - start)
        ratios = {m: np.median(np.array(timed[m]) / np.array(timed['Metropolis'])) for m in methods}
        for method in methods:
            setup, _, images = results[method]
            results[method] = (setup, float(np.median(timed[method])), images)
            print(f'  {label} {method}: interleaved rounds {", ".join(f"{t:.2f}" for t in timed[method])}'
                  f' s, median {np.median(timed[method]):.2f} s, median ratio to Metropolis '
                  f'{ratios[method]:.2f}', flush=True)
        for sampler in samplers.values():
            Delete(sampler)
    reference = results['Independent'][2]
    for model in models:
        ref = np.mean(reference[model][:K], axis=0)
        kept = ref >= 0.25 * ref[ref > 0].mean()
        measured = {m: (results[m][1],) + tau(reference[model][:K], kept, results[m][2][model][-S:])
                    for m in methods}
        tm, _, taum, _ = measured['Metropolis']
        for method, (seconds, v, t, sd) in measured.items():
            shown = f'{method}>{drew[method]}' if method in drew else method
            rows.append(dict(volume=label, dimensions='x'.join(map(str, dims)), method=shown,
                             model=model, points=N, pixels_kept=int(kept.sum()),
                             setup_seconds=round(results[method][0], 3), seconds=round(seconds, 3),
                             iid_rms_error=round(float(np.sqrt(v)), 5),
                             rms_error=round(float(np.sqrt(max(t, 0) * v)), 5),
                             tau=round(float(t), 4),
                             tau_sd=round(float(sd), 4) if method == 'Independent' else '',
                             error_per_second_vs_metropolis=round(float(taum * tm / (t * seconds)), 3)))
            if method == 'Independent' and abs(t - 1) > 5 * sd:
                failures.append(f'{label} {model}: Independent tau {t:.3f}, not 1 +- 5 x {sd:.3f}')
    Delete(subset)

print(f'\n{"volume":9} | {"method":21} | {"model":20} | set-up s | seconds | iid RMS | '
      f'tau (sd)        | error/s vs Metropolis')
for r in rows:
    sd = f'({r["tau_sd"]:.3f})' if r['tau_sd'] != '' else ''
    print(f'{r["volume"]:9} | {r["method"]:21} | {r["model"]:20} | {r["setup_seconds"]:8.2f} | '
          f'{r["seconds"]:7.2f} | {r["iid_rms_error"]:7.4f} | {r["tau"]:7.3f} {sd:7} | '
          f'{r["error_per_second_vs_metropolis"]:6.2f}')
print(f'total {time.perf_counter() - begin:.0f} s')
with open(args.csv, 'w', newline='') as f:
    writer = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    writer.writeheader()
    writer.writerows(rows)
print('wrote', args.csv)
if failures:
    print('FAILED:\n  ' + '\n  '.join(failures))
    sys.exit(1)
