"""Tetrahedra at scale: the sampler's set-up, its chains and the first image on a real volume.

The brain MRI of ../shared/data (T1, 197 x 233 x 189), subsampled by --stride with
ExtractSubset and cut into tetrahedra with Tetrahedralize (5 a voxel: 5.34M at stride 2),
the real volumes' transfer function (60:0, 90:1, 140:0.2, 255:0). It reports, in one process:

- the set-up: the first execution with 1,000 points;
- the chains: --points points on the kept set-up (it fails if the set-up was rebuilt);
- the X-ray image (256^2) of those points;
- the first image: the three together.

Without --data (the ctest smoke run) the volume is a Wavelet of --wavelet^3 points, RTData,
with the transfer function rescaled to its range.

    pvpython Testing/Benchmarks/tetra_setup.py --plugin build/.../MetropolisSampling.so \\
        --data ../shared/data/mni_icbm152_t1_2009a.vti
"""
import argparse
import sys
import time

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument('--plugin', required=True, help='path of MetropolisSampling.so')
parser.add_argument('--data', help='the brain MRI .vti (else a Wavelet)')
parser.add_argument('--stride', type=int, default=2)
parser.add_argument('--wavelet', type=int, default=16)
parser.add_argument('--points', type=int, default=4000000)
parser.add_argument('--threads', type=int, default=2)
parser.add_argument('--method', default='Automatic', choices=['Automatic', 'Independent', 'Metropolis'],
                    help='SamplingMethod (the output says which one drew the points)')
args = parser.parse_args()

from paraview.simple import (CreatePiecewiseFunction, ExtractSubset, LoadPlugin, OutputPort,
                             Tetrahedralize, Wavelet, XMLImageDataReader)

ns = globals()
LoadPlugin(args.plugin, remote=False, ns=ns)
if args.data:
    volume = XMLImageDataReader(FileName=[args.data])
    array, tf = 'T1', [60, 0, 90, 1, 140, 0.2, 255, 0]
else:
    h = args.wavelet // 2
    volume = Wavelet(WholeExtent=[-h, h - 1, -h, h - 1, -h, h - 1])
    # The same shape over RTData's range (about 37-277).
    array, tf = 'RTData', [100, 0, 130, 1, 180, 0.2, 277, 0]
volume.UpdatePipeline()
extent = volume.GetDataInformation().GetExtent()
subset = ExtractSubset(Input=volume, VOI=list(extent), SampleRateI=args.stride,
                       SampleRateJ=args.stride, SampleRateK=args.stride)
tetrahedra = Tetrahedralize(Input=subset)
tetrahedra.UpdatePipeline()
info = tetrahedra.GetDataInformation()
print(f'{info.GetNumberOfCells()} tetrahedra, {info.GetNumberOfPoints()} points '
      f'({"brain MRI" if args.data else "Wavelet"}, stride {args.stride})', flush=True)

function = CreatePiecewiseFunction(
    Points=[v for x, y in zip(tf[0::2], tf[1::2]) for v in (x, y, 0.5, 0.0)])
sampler = ns['MetropolisPointSampler'](Input=tetrahedra, Scalars=['POINTS', array])
sampler.TransferFunction = function
sampler.NumberOfThreads = args.threads
sampler.SamplingMethod = args.method
sampler.NumberOfPoints = 1000
t = time.time()
sampler.UpdatePipeline()
setup = time.time() - t
sampler.NumberOfPoints = args.points
t = time.time()
sampler.UpdatePipeline()
chains = time.time() - t
accumulator = ns['ParticleImageAccumulator'](Input=sampler, Source=OutputPort(sampler, 1))
accumulator.RenderingModel = 'XRay'
accumulator.Resolution = [256, 256]
t = time.time()
accumulator.UpdatePipeline()
image = time.time() - t
sampler.UpdatePropertyInformation()
setups = sampler.GetPropertyValue('NumberOfSetUps')
points = sampler.GetDataInformation().GetNumberOfPoints()
rate = args.points / chains / 1e6
fields = sampler.GetClientSideObject().GetOutputDataObject(0).GetFieldData()
used = fields.GetAbstractArray('SamplingMethod').GetValue(0)
acceptance = fields.GetArray('AcceptanceRate').GetValue(0)
print(f'set-up {setup:.2f} s; {args.points} points on the kept set-up ({used}, acceptance '
      f'{acceptance:.3f}) {chains:.2f} s = '
      f'{rate:.2f} M points/s ({rate / args.threads:.2f} per core, {args.threads} threads); '
      f'X-ray 256^2 {image:.2f} s; first image {setup + chains + image:.2f} s; '
      f'{setups} set-up(s)', flush=True)
if setups != 1 or points != args.points:
    print(f'FAILED: {setups} set-ups (expected 1), {points} points (expected {args.points})')
    sys.exit(1)
