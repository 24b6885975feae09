"""The multiblock case's data, written from the GUI's Python shell (Run Script, played by
multiblock.xml) before the File > Open dialog opens it: two_wavelets.vtm, a
vtkMultiBlockDataSet of two disjoint Wavelet images (point array RTData) of different
extents and origins, side by side along x so that the default view (down -z) projects
them to two separate rectangles.

Inline binary pieces (SetDataModeToBinary): Debian's expat rejects appended raw XML.
"""
import os

from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet
from vtkmodules.vtkImagingCore import vtkImageChangeInformation, vtkRTAnalyticSource
from vtkmodules.vtkIOXML import vtkXMLMultiBlockDataWriter

# (whole extent, origin translation): block 0 covers [-10, 10]^3, block 1
# x [26, 38], y [-4, 12], z [-10, 10]: a gap of 16 along x between them.
WAVELET_BLOCKS = (((-10, 10, -10, 10, -10, 10), (0.0, 0.0, 0.0)),
                  ((-6, 6, -8, 8, -10, 10), (32.0, 4.0, 0.0)))


def write_two_wavelets(path):
    blocks = vtkMultiBlockDataSet()
    for k, (extent, translation) in enumerate(WAVELET_BLOCKS):
        wavelet = vtkRTAnalyticSource()
        wavelet.SetWholeExtent(*extent)
        moved = vtkImageChangeInformation()
        moved.SetInputConnection(wavelet.GetOutputPort())
        moved.SetOriginTranslation(*translation)
        moved.Update()
        blocks.SetBlock(k, moved.GetOutput())
    writer = vtkXMLMultiBlockDataWriter()
    writer.SetFileName(path)
    writer.SetInputData(blocks)
    writer.SetDataModeToBinary()
    if writer.Write() != 1:
        raise RuntimeError(f'could not write {path}')


write_two_wavelets(os.path.join(os.environ['METROPOLIS_GUI_OUTPUT'], 'two_wavelets.vtm'))
