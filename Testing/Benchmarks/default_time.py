"""Seconds of one plugin build's default sampler (every property at its default but the
scalars, the transfer function and 4M points) on a volume, for comparing builds in
alternating processes (two plugins cannot load into one process):

    for i in 1 2 3 4 5; do
      pvpython Testing/Benchmarks/default_time.py <old build's MetropolisSampling.so> brain 5
      pvpython Testing/Benchmarks/default_time.py <this build's MetropolisSampling.so> brain 5
    done

Volumes: brain, segmented, tornado (as real_volumes.py; the data in ../shared/data). A
first run of 1,000 points and one of 4M are untimed (set-up, first touch of the buffers);
then R runs with a new Seed each; prints the method the default drew with and the median.
"""
import sys, time, os
import numpy as np
from paraview.simple import *
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData
plugin, name, R = sys.argv[1], sys.argv[2], int(sys.argv[3])
ns = globals()
LoadPlugin(plugin, remote=False, ns=ns)
def function(pairs):
    return CreatePiecewiseFunction(Points=[v for x, y in pairs for v in (x, y, 0.5, 0.0)])
data = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'shared',
                    'data', 'mni_icbm152_t1_2009a.vti')
if name == 'tornado':
    src = ns['TornadoSource'](Dimensions=[256] * 3, GenerateVelocity=0)
    array, tf = 'VelocityMagnitude', [(0.0, 0.0), (0.2, 0.0), (0.32, 1.0)]
else:
    reader = XMLImageDataReader(FileName=[data]); reader.UpdatePipeline()
    if name == 'brain':
        src, array, tf = reader, 'T1', [(60, 0), (90, 1), (140, 0.2), (255, 0)]
    else:
        mri = reader.GetClientSideObject().GetOutput()
        t1 = numpy_support.vtk_to_numpy(mri.GetPointData().GetArray('T1'))
        labels = numpy_support.numpy_to_vtk(np.digitize(t1, [30, 70, 110]).astype(np.uint8))
        labels.SetName('Label')
        image = vtkImageData(); image.CopyStructure(mri); image.GetPointData().SetScalars(labels)
        src = PVTrivialProducer(); src.GetClientSideObject().SetOutput(image)
        array, tf = 'Label', [(1.5, 0), (2, 1), (2.5, 0)]
s = ns['MetropolisPointSampler'](Input=src, Scalars=['POINTS', array])
s.TransferFunction = function(tf)
s.NumberOfPoints = 1000
s.UpdatePipeline()
s.NumberOfPoints = 4000000
o = s.GetClientSideObject()
o.Update()
times = []
for r in range(R):
    s.Seed = r + 11
    t = time.perf_counter(); o.Update(); times.append(time.perf_counter() - t)
fd = o.GetOutput().GetFieldData()
m = fd.GetAbstractArray('SamplingMethod')
m = m.GetValue(0) if m is not None else 'Metropolis(old default)'
print(f'{name} {m} median {np.median(times):.3f} runs ' + ' '.join(f'{t:.3f}' for t in times), flush=True)
