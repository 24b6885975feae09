"""The README's pictures: ParaView's Volume representation beside the Metropolis Image's
EmissionAbsorption model of the same MRI, colour map, opacity and camera, and their
difference; prints the per-pixel RMS difference and PSNR (8-bit pictures over black).

    xvfb-run -a pvpython Docs/examples/emission_absorption_pictures.py \\
        --plugin build/lib/x86_64-linux-gnu/paraview-5.11/plugins/MetropolisSampling/MetropolisSampling.so \\
        --data ../shared/data/mni_icbm152_t1_2009a.vti [--points 20000000] [--out Docs/images]

Both pictures use one opacity curve (the Volume representation's Scalar Opacity Function) and its Scalar Opacity Unit
Distance: the Volume representation through its ray caster (Mesa's llvmpipe here), the
sampler in Transfer Function Mode Opacity (PostClassification, as the ray casters
interpolate) with the same curve and unit distance. The camera is parallel (the
accumulator's projection), looking down -y (a coronal view).
"""
import argparse
import os
import time

import numpy as np
import paraview.simple
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader, vtkPNGWriter
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.util.numpy_support import numpy_to_vtk

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument('--plugin', required=True)
parser.add_argument('--data', required=True)
parser.add_argument('--points', type=int, default=20000000)
parser.add_argument('--size', type=int, nargs=2, default=[400, 400])
parser.add_argument('--mapper', default='Smart', help="the Volume representation's Volume Rendering Mode")
parser.add_argument('--out', default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                  '..', 'images'))
args = parser.parse_args()
LoadPlugin(args.plugin, remote=False, ns=globals())
import metropolis_sampling  # noqa: E402, F401

W, H = args.size
paraview.simple._DisableFirstRenderCameraReset()  # the cameras set below are kept
mri = XMLImageDataReader(FileName=[args.data])
mri.PointArrayStatus = ['T1']
mri.UpdatePipeline()
lut = GetColorTransferFunction('T1')
# Never rescaled: both pictures must use the same curves (ColorBy would otherwise rescale
# the colour map and its opacity to each input's range).
lut.AutomaticRescaleRangeMode = 'Never'
lut.ApplyPreset('Inferno (matplotlib)', True)
lut.RescaleTransferFunction(0.0, 255.0)
# A curve of its own (not the colour map's, which ColorBy rescales to each input's range).
opacity = CreatePiecewiseFunction(Points=[0.0, 0.0, 0.5, 0.0, 60.0, 0.0, 0.5, 0.0, 90.0, 0.03, 0.5, 0.0,
                  140.0, 0.15, 0.5, 0.0, 255.0, 0.3, 0.5, 0.0])
curve = list(opacity.Points)
unit = 2.0


def make_view():
    view = CreateRenderView()
    view.ViewSize = [W, H]
    view.Background = [0.0, 0.0, 0.0]
    view.UseColorPaletteForBackground = 0
    view.OrientationAxesVisibility = 0
    return view


def set_camera(view):
    """After Show (which may reset the camera): the same parallel camera in both views."""
    view.CameraParallelProjection = 1
    view.CameraFocalPoint = [98.0, 116.0, 94.0]
    view.CameraPosition = [98.0, -400.0, 94.0]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.CameraParallelScale = 118.0


def shot(view, name):
    path = os.path.join(args.out, name)
    SaveScreenshot(path, view, ImageResolution=[W, H], TransparentBackground=0)
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    w, h = image.GetDimensions()[:2]
    return vtk_to_numpy(image.GetPointData().GetScalars()).reshape(h, w, -1)[:, :, :3].astype(float)


volume_view = make_view()
volume = Show(mri, volume_view)
volume.SetRepresentationType('Volume')
ColorBy(volume, ('POINTS', 'T1'))
volume.LookupTable = lut
volume.ScalarOpacityFunction = opacity
volume.ScalarOpacityUnitDistance = unit
volume.VolumeRenderingMode = args.mapper
set_camera(volume_view)
lut.RescaleTransferFunction(0.0, 255.0)
start = time.perf_counter()
Render(volume_view)
volume_first = time.perf_counter() - start
reference = shot(volume_view, 'mri_volume.png')

points_view = make_view()
sampler = MetropolisPointSampler(Input=mri, Scalars=['POINTS', 'T1'], TransferFunction=opacity,
                                 FollowColorMapOpacity=0, NumberOfPoints=args.points, Seed=1,
                                 Classification='PostClassification',
                                 TransferFunctionMode='Opacity', ScalarOpacityUnitDistance=unit,
                                 SamplingMethod='Independent')
start = time.perf_counter()
sampler.UpdatePipeline()
sampled = time.perf_counter() - start
display = Show(sampler, points_view)
display.SetRepresentationType('Metropolis Image')
display.ImageRenderingModel = 'EmissionAbsorption'
ColorBy(display, ('POINTS', 'T1'))
display.LookupTable = lut
set_camera(points_view)
lut.RescaleTransferFunction(0.0, 255.0)  # (ColorBy rescaled it to the points' range)
start = time.perf_counter()
Render(points_view)
picture_first = time.perf_counter() - start
ours = shot(points_view, 'mri_metropolis_emission_absorption.png')

assert list(opacity.Points) == curve and list(lut.RGBPoints)[0] == 0.0, 'a curve was rescaled'
difference = np.abs(ours - reference)
rms = float(np.sqrt(np.mean((ours - reference) ** 2)))
lit = reference.sum(axis=2) > 0
rms_lit = float(np.sqrt(np.mean((ours[lit] - reference[lit]) ** 2)))
psnr = 20.0 * np.log10(255.0 / rms) if rms > 0 else float('inf')
print('Volume representation: first render %.2f s; sampler %d points %.2f s, picture %.2f s'
      % (volume_first, args.points, sampled, picture_first))
print('RMS difference %.2f of 255 over all pixels (%.2f over the %d lit pixels), PSNR %.1f dB; '
      'mean level: Volume %.1f, ours %.1f' % (rms, rms_lit, lit.sum(), psnr, reference.mean(),
                                               ours.mean()))
# The difference, 4 x brighter, as a PNG.
image = vtkImageData()
image.SetDimensions(W, H, 1)
scaled = np.clip(4.0 * difference, 0, 255).astype(np.uint8).reshape(-1, 3)
array = numpy_to_vtk(np.ascontiguousarray(scaled), deep=1)
image.GetPointData().SetScalars(array)
writer = vtkPNGWriter()
writer.SetFileName(os.path.join(args.out, 'mri_difference_x4.png'))
writer.SetInputData(image)
writer.Write()
