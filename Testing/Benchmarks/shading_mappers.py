"""Shading against VTK's image ray casters: the tornado 64^3 (white, Opacity mode, u = 2,
an oblique parallel view, 128 x 128, 4M independent points with Normals), ours with Shade
off and with two coefficient sets against vtkFixedPointVolumeRayCastMapper and
vtkGPUVolumeRayCastMapper (sample distance 0.25, the renderer's headlight), side by side.

    xvfb-run -a -s "-screen 0 1600x1200x24" pvpython Testing/Benchmarks/shading_mappers.py \
        build/lib/x86_64-linux-gnu/paraview-5.11/plugins/MetropolisSampling/MetropolisSampling.so

Prints the RMS colour difference (premultiplied, [0, 1]) and the mean colour of each.
"""
import os
import sys
import numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'Python'))
from paraview.simple import *
from paraview import servermanager as sm
from vtkmodules.util.numpy_support import vtk_to_numpy
from volume_mapper_reference import Frame, render
from vtkmodules.vtkRenderingCore import vtkColorTransferFunction
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
LoadPlugin(sys.argv[1], remote=False, ns=globals())
t = TornadoSource(Dimensions=[64, 64, 64]); t.UpdatePipeline()
img = sm.Fetch(t)
name = 'VelocityMagnitude'
ctf = vtkColorTransferFunction(); ctf.AddRGBPoint(0, 1, 1, 1); ctf.AddRGBPoint(1, 1, 1, 1)
pwf = vtkPiecewiseFunction()
for x, y in [(0, 0), (0.15, 0), (0.3, 0.5), (1.0, 0.8)]: pwf.AddPoint(x, y)
u = 2.0
b = img.GetBounds(); c = [(b[0]+b[1])/2, (b[2]+b[3])/2, (b[4]+b[5])/2]
frame = Frame(direction=(0.3, -0.2, -1.0), up=(0, 1, 0), center=c, height=1.3 * (b[3]-b[2]), width_px=128, height_px=128)
op = CreatePiecewiseFunction(Points=[0, 0, .5, 0, .15, 0, .5, 0, .3, .5, .5, 0, 1.0, .8, .5, 0])
s = MetropolisPointSampler(Input=t, Scalars=['POINTS', name], TransferFunction=op, TransferFunctionMode='Opacity',
    ScalarOpacityUnitDistance=u, Classification='PostClassification', SamplingMethod='Independent', NumberOfPoints=4000000, GenerateNormals=1)
for shade in (None, dict(ambient=0.2, diffuse=0.8, specular=0.0, power=10.0), dict(ambient=0.1, diffuse=0.7, specular=0.2, power=10.0)):
    a = ParticleImageAccumulator(Input=s, RenderingModel='EmissionAbsorption', ViewDirection=list(frame.direction) if hasattr(frame, 'direction') else [0.3, -0.2, -1.0],
        ViewUp=[0, 1, 0], ViewCenter=c, ViewHeight=1.3 * (b[3]-b[2]), Resolution=[128, 128], UseColors=0)
    if shade:
        a.Shade = 1; a.Ambient = shade['ambient']; a.Diffuse = shade['diffuse']; a.Specular = shade['specular']; a.SpecularPower = shade['power']
    im = sm.Fetch(a)
    ours = vtk_to_numpy(im.GetPointData().GetArray('ColorEstimate')).reshape(128, 128, 3)
    Delete(a)
    for mapper in ('fixed', 'gpu'):
        pic = render(img, name, ctf, pwf, u, mapper, frame, sample_distance=0.25, shading=shade)
        d = ours - pic.color
        print('shade', shade, mapper, 'RMS colour diff %.4f' % np.sqrt(np.mean(d ** 2)), 'mean ours %.4f mapper %.4f' % (ours.mean(), pic.color.mean()))
