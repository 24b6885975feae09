"""The data sets compare_outputs.py samples, built in VTK (deterministic, independent of the
plugin): images (oblique, with hidden cells, cell data), rectilinear, structured and explicit
structured grids, hexahedra, mixed cells, a surface, composites, AMR and a time series."""
import os


def field_f(x, y, z):
    import numpy as np
    return np.maximum(0.0, 1.0 + 0.5 * np.sin(x / 4.0) * np.cos(y / 5.0) - z / 30.0)


def add_point_field(ds, name='f'):
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy, numpy_to_vtk
    if ds.IsA('vtkPointSet'):
        p = vtk_to_numpy(ds.GetPoints().GetData()).astype(np.float64)
    else:
        p = np.array([ds.GetPoint(i) for i in range(ds.GetNumberOfPoints())])
    a = numpy_to_vtk(np.ascontiguousarray(field_f(p[:, 0], p[:, 1], p[:, 2])), deep=1)
    a.SetName(name)
    ds.GetPointData().AddArray(a)
    ds.GetPointData().SetActiveScalars(name)
    return ds


def add_cell_field(ds, name='c'):
    import numpy as np
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkFiltersCore import vtkCellCenters
    centres = vtkCellCenters()
    centres.SetInputData(ds)
    centres.Update()
    from vtkmodules.util.numpy_support import vtk_to_numpy
    p = vtk_to_numpy(centres.GetOutput().GetPoints().GetData()).astype(np.float64)
    a = numpy_to_vtk(np.ascontiguousarray(field_f(p[:, 0], p[:, 1], p[:, 2])), deep=1)
    a.SetName(name)
    ds.GetCellData().AddArray(a)
    return ds


def make_image(dims=(24, 24, 24), origin=(0.0, 0.0, 0.0), spacing=(1.0, 1.0, 1.0),
               direction=None, cls='vtkImageData'):
    import vtkmodules.vtkCommonDataModel as dm
    image = getattr(dm, cls)()
    image.SetDimensions(*dims)
    image.SetOrigin(*origin)
    image.SetSpacing(*spacing)
    if direction is not None:
        image.SetDirectionMatrix(*direction)
    return add_point_field(image)


def rotation():
    import math
    a, b = math.radians(30.0), math.radians(20.0)
    rz = [[math.cos(a), -math.sin(a), 0.0], [math.sin(a), math.cos(a), 0.0], [0.0, 0.0, 1.0]]
    rx = [[1.0, 0.0, 0.0], [0.0, math.cos(b), -math.sin(b)], [0.0, math.sin(b), math.cos(b)]]
    m = [[sum(rz[i][k] * rx[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    return [m[i][j] for i in range(3) for j in range(3)]


def make_hidden_image():
    """An image whose vtkGhostType marks cells hidden (32) and duplicated (1): no density."""
    import numpy as np
    from vtkmodules.util.numpy_support import numpy_to_vtk
    image = make_image((20, 20, 20))
    nc = image.GetNumberOfCells()
    g = np.zeros(nc, np.uint8)
    i = np.arange(nc) % 19
    g[i < 4] = 32
    g[(i >= 15) & (np.arange(nc) // 19 % 19 < 5)] = 1
    a = numpy_to_vtk(g, deep=1)
    a.SetName('vtkGhostType')
    image.GetCellData().AddArray(a)
    return image


def graded(n, length, grading):
    import numpy as np
    t = np.linspace(0.0, 1.0, n)
    return length * (grading ** t - 1.0) / (grading - 1.0)


def make_rectilinear():
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonDataModel import vtkRectilinearGrid
    grid = vtkRectilinearGrid()
    grid.SetDimensions(24, 20, 22)
    for setter, n, length, g in ((grid.SetXCoordinates, 24, 23.0, 3.0),
                                 (grid.SetYCoordinates, 20, 19.0, 0.5),
                                 (grid.SetZCoordinates, 22, 21.0, 2.0)):
        setter(numpy_to_vtk(graded(n, length, g), deep=1))
    return add_point_field(grid)


def lattice(nx, ny, nz, shear=True):
    import numpy as np
    z, y, x = np.meshgrid(np.arange(nz, dtype=float), np.arange(ny, dtype=float),
                          np.arange(nx, dtype=float), indexing='ij')
    x, y, z = x.ravel(), y.ravel(), z.ravel()
    if shear:
        x, y, z = x + 0.3 * y, y + 0.1 * z, z + 0.15 * x + 0.05 * np.sin(y)
    return np.ascontiguousarray(np.stack([x, y, z], axis=1))


def vtk_points(p):
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonCore import vtkPoints
    points = vtkPoints()
    points.SetData(numpy_to_vtk(p, deep=1))
    return points


def make_structured():
    from vtkmodules.vtkCommonDataModel import vtkStructuredGrid
    grid = vtkStructuredGrid()
    grid.SetDimensions(20, 18, 16)
    grid.SetPoints(vtk_points(lattice(20, 18, 16)))
    return add_point_field(grid)


def hex_connectivity(nx, ny, nz):
    import numpy as np
    k, j, i = np.meshgrid(np.arange(nz - 1), np.arange(ny - 1), np.arange(nx - 1),
                          indexing='ij')
    base = (i + nx * (j + ny * k)).ravel()
    dx, dy, dz = 1, nx, nx * ny
    return np.stack([base, base + dx, base + dx + dy, base + dy, base + dz,
                     base + dz + dx, base + dz + dx + dy, base + dz + dy], axis=1)


def cell_array(conn):
    import numpy as np
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonCore import VTK_ID_TYPE
    from vtkmodules.vtkCommonDataModel import vtkCellArray
    flat = [np.asarray(c, np.int64) for c in conn]
    offsets = np.concatenate([[0], np.cumsum([len(c) for c in flat])]).astype(np.int64)
    cells = vtkCellArray()
    cells.SetData(numpy_to_vtk(offsets, deep=1, array_type=VTK_ID_TYPE),
                  numpy_to_vtk(np.concatenate(flat).astype(np.int64), deep=1,
                               array_type=VTK_ID_TYPE))
    return cells


def make_hexahedra():
    from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid, VTK_HEXAHEDRON
    nx, ny, nz = 16, 15, 14
    grid = vtkUnstructuredGrid()
    grid.SetPoints(vtk_points(lattice(nx, ny, nz)))
    conn = hex_connectivity(nx, ny, nz)
    grid.SetCells(VTK_HEXAHEDRON, cell_array(list(conn)))
    return add_point_field(grid)


def make_explicit_structured():
    from vtkmodules.vtkCommonDataModel import vtkExplicitStructuredGrid
    nx, ny, nz = 14, 13, 12
    grid = vtkExplicitStructuredGrid()
    grid.SetDimensions(nx, ny, nz)
    grid.SetPoints(vtk_points(lattice(nx, ny, nz)))
    grid.SetCells(cell_array(list(hex_connectivity(nx, ny, nz))))
    return add_point_field(grid)


def make_mixed():
    """Boxes of a sheared lattice, each a hexahedron, two wedges, six pyramids around an
    added centre point or six (Kuhn) tetrahedra, by (i + j + k) mod 4."""
    import numpy as np
    from vtkmodules.vtkCommonDataModel import (vtkUnstructuredGrid, VTK_HEXAHEDRON,
                                               VTK_WEDGE, VTK_PYRAMID, VTK_TETRA)
    from vtkmodules.util.numpy_support import numpy_to_vtk
    nx, ny, nz = 11, 10, 9
    p = lattice(nx, ny, nz)
    points = [p]
    extra = len(p)
    types, conn = [], []
    for (i, j, k), h in zip(np.ndindex(nz - 1, ny - 1, nx - 1), hex_connectivity(nx, ny, nz)):
        kind = (i + j + k) % 4
        c = [int(v) for v in h]   # 0..3 bottom (counter-clockwise), 4..7 top
        if kind == 0:
            types.append(VTK_HEXAHEDRON)
            conn.append(c)
        elif kind == 1:   # split along the diagonal plane through edges 0-4 and 2-6
            types += [VTK_WEDGE, VTK_WEDGE]
            conn += [[c[0], c[1], c[2], c[4], c[5], c[6]], [c[0], c[2], c[3], c[4], c[6], c[7]]]
        elif kind == 2:
            centre = p[c].mean(axis=0)
            points.append(centre[None, :])
            m = extra
            extra += 1
            faces = [[c[0], c[3], c[2], c[1]], [c[4], c[5], c[6], c[7]],
                     [c[0], c[1], c[5], c[4]], [c[1], c[2], c[6], c[5]],
                     [c[2], c[3], c[7], c[6]], [c[3], c[0], c[4], c[7]]]
            for f in faces:
                types.append(VTK_PYRAMID)
                conn.append(f + [m])
        else:
            corners = [c[0], c[1], c[3], c[2], c[4], c[5], c[7], c[6]]   # bit order x,y,z
            for order in ((1, 2, 4), (1, 4, 2), (2, 1, 4), (2, 4, 1), (4, 1, 2), (4, 2, 1)):
                ids, corner = [corners[0]], 0
                for bit in order:
                    corner |= bit
                    ids.append(corners[corner])
                types.append(VTK_TETRA)
                conn.append(ids)
    grid = vtkUnstructuredGrid()
    grid.SetPoints(vtk_points(np.ascontiguousarray(np.concatenate(points))))
    grid.SetCells(numpy_to_vtk(np.array(types, np.uint8), deep=1), cell_array(conn))
    return add_point_field(grid)


def make_surface():
    """Quads only (a vtkUnstructuredGrid without 3-D cells): the sampler refuses it."""
    import numpy as np
    from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid, VTK_QUAD
    nx, ny = 10, 10
    p = lattice(nx, ny, 1, shear=False)
    j, i = np.meshgrid(np.arange(ny - 1), np.arange(nx - 1), indexing='ij')
    b = (i + nx * j).ravel()
    grid = vtkUnstructuredGrid()
    grid.SetPoints(vtk_points(p))
    grid.SetCells(VTK_QUAD, cell_array(list(np.stack([b, b + 1, b + 1 + nx, b + nx], 1))))
    return add_point_field(grid)


def translated(ds, offset):
    from vtkmodules.vtkCommonTransforms import vtkTransform
    from vtkmodules.vtkFiltersGeneral import vtkTransformFilter
    t = vtkTransform()
    t.Translate(*offset)
    f = vtkTransformFilter()
    f.SetTransform(t)
    f.SetInputData(ds)
    f.Update()
    out = f.GetOutput().NewInstance()
    out.DeepCopy(f.GetOutput())
    return out


def make_multiblock():
    """Mixed leaves with names, a null node and a nested block."""
    from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet, vtkCompositeDataSet
    root = vtkMultiBlockDataSet()
    leaves = [('image', make_image((14, 14, 14))),
              ('null', None),
              ('structured', translated(make_structured(), (30.0, 0.0, 0.0))),
              ('nested', None)]
    nested = vtkMultiBlockDataSet()
    nested.SetBlock(0, translated(make_mixed(), (0.0, 30.0, 0.0)))
    nested.GetMetaData(0).Set(vtkCompositeDataSet.NAME(), 'mixed')
    nested.SetBlock(1, make_surface())
    nested.GetMetaData(1).Set(vtkCompositeDataSet.NAME(), 'surface (no volume)')
    for i, (name, ds) in enumerate(leaves):
        root.SetBlock(i, nested if name == 'nested' else ds)
        root.GetMetaData(i).Set(vtkCompositeDataSet.NAME(), name)
    return root


def make_collection():
    from vtkmodules.vtkCommonDataModel import (vtkPartitionedDataSetCollection,
                                               vtkPartitionedDataSet, vtkCompositeDataSet,
                                               vtkDataAssembly)
    pdc = vtkPartitionedDataSetCollection()
    first = vtkPartitionedDataSet()
    first.SetPartition(0, make_image((12, 12, 12)))
    first.SetPartition(1, make_image((12, 12, 12), origin=(11.0, 0.0, 0.0)))
    second = vtkPartitionedDataSet()
    second.SetPartition(0, translated(make_hexahedra(), (0.0, 0.0, 30.0)))
    pdc.SetPartitionedDataSet(0, first)
    pdc.SetPartitionedDataSet(1, second)
    pdc.GetMetaData(0).Set(vtkCompositeDataSet.NAME(), 'images')
    pdc.GetMetaData(1).Set(vtkCompositeDataSet.NAME(), 'hexahedra')
    assembly = vtkDataAssembly()
    node = assembly.AddNode('grids')
    assembly.AddDataSetIndex(node, 0)
    assembly.AddDataSetIndex(node, 1)
    pdc.SetDataAssembly(assembly)
    return pdc


def make_partitioned():
    from vtkmodules.vtkCommonDataModel import vtkPartitionedDataSet
    pds = vtkPartitionedDataSet()
    pds.SetPartition(0, make_image((12, 12, 12)))
    pds.SetPartition(1, make_image((12, 12, 12), origin=(0.0, 11.0, 0.0)))
    return pds


def make_nonoverlapping_amr():
    from vtkmodules.vtkCommonDataModel import vtkNonOverlappingAMR
    amr = vtkNonOverlappingAMR()
    amr.Initialize(2, [1, 1])
    amr.SetDataSet(0, 0, make_image((12, 12, 12), cls='vtkUniformGrid'))
    amr.SetDataSet(1, 0, make_image((12, 12, 12), origin=(11.0, 0.0, 0.0),
                                    spacing=(0.5, 0.5, 0.5), cls='vtkUniformGrid'))
    return amr


def write_time_series(folder):
    """Three .vti images of a moving blob listed in a .pvd."""
    import numpy as np
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOXML import vtkXMLImageDataWriter
    entries = []
    times = [0.0, 1.0, 2.5]
    for k, t in enumerate(times):
        im = vtkImageData()
        im.SetDimensions(20, 20, 20)
        im.SetSpacing(1.0 / 19, 1.0 / 19, 1.0 / 19)
        z, y, x = np.meshgrid(*[np.linspace(0, 1, 20)] * 3, indexing='ij')
        c = (0.3 + 0.1 * t, 0.5 - 0.05 * t, 0.4 + 0.05 * t)
        blob = np.exp(-((x - c[0]) ** 2 + (y - c[1]) ** 2 + (z - c[2]) ** 2) / (2 * 0.1 ** 2))
        a = numpy_to_vtk(blob.ravel(), deep=1)
        a.SetName('Blob')
        im.GetPointData().AddArray(a)
        name = f'blob_{k}.vti'
        w = vtkXMLImageDataWriter()
        w.SetFileName(os.path.join(folder, name))
        w.SetInputData(im)
        w.SetDataModeToBinary()
        w.Write()
        entries.append(f'    <DataSet timestep="{t!r}" part="0" file="{name}"/>')
    pvd = os.path.join(folder, 'blob.pvd')
    with open(pvd, 'w') as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n'
                '  <Collection>\n' + '\n'.join(entries) + '\n  </Collection>\n</VTKFile>\n')
    return pvd, times
