"""The route test's volume, written from the GUI's Python shell (Run Script, played by
route.xml) before the File > Open dialog opens it: the tornado on 48^3 points as image
data with its VelocityMagnitude, as a user's own volume would come (inline binary XML)."""
import os

from vtkmodules.vtkIOXML import vtkXMLImageDataWriter
from paraview import servermanager as sm
from paraview import simple

OUTPUT = os.environ['METROPOLIS_GUI_OUTPUT']
tornado = simple.TornadoSource(Dimensions=[48, 48, 48], GenerateVelocity=0)
tornado.UpdatePipeline()
writer = vtkXMLImageDataWriter()
writer.SetInputData(sm.Fetch(tornado))
writer.SetFileName(os.path.join(OUTPUT, 'tornado48.vti'))
writer.SetDataModeToBinary()
writer.Write()
simple.Delete(tornado)
