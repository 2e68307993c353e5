"""Reads a .vtp file with VTK's own reader (pip package `vtk`) and prints what a ParaView user
would see, as JSON: point and vertex counts, the point arrays' names, and the values of the arrays
named on the command line."""
import json
import sys

from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

reader = vtkXMLPolyDataReader()
reader.SetFileName(sys.argv[1])
reader.Update()
data = reader.GetOutput()
point_data = data.GetPointData()
out = {
    "points": data.GetNumberOfPoints(),
    "verts": data.GetNumberOfVerts(),
    "arrays": [point_data.GetArrayName(i) for i in range(point_data.GetNumberOfArrays())],
    "coordinates": vtk_to_numpy(data.GetPoints().GetData()).tolist(),
}
for name in sys.argv[2:]:
    out[name] = vtk_to_numpy(point_data.GetArray(name)).tolist()
print(json.dumps(out))
