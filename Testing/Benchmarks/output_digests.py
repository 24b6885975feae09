"""SHA-256 digests of VTK data objects, for compare_outputs.py: every array's name, type,
components and bytes (strings included), cells, active attributes, and a composite's
structure (block names, null nodes, assemblies, AMR levels and boxes), never a memory
address."""
import hashlib


def _update(h, *items):
    for item in items:
        if isinstance(item, (bytes, bytearray)):
            data = bytes(item)
        else:
            data = repr(item).encode()
            if b'_p_void' in data:   # a C pointer the wrapping could not size: an address
                raise RuntimeError(f'digest of a pointer: {item!r}')
        h.update(len(data).to_bytes(8, 'little'))
        h.update(data)


def _array_bytes(a):
    from vtkmodules.util.numpy_support import vtk_to_numpy
    if a.IsA('vtkDataArray'):
        if a.GetNumberOfTuples() == 0:
            return b''
        try:
            return vtk_to_numpy(a).tobytes()
        except Exception:   # noqa: BLE001: bit arrays and other odd layouts
            n = a.GetNumberOfTuples() * a.GetNumberOfComponents()
            return repr([a.GetComponent(i // a.GetNumberOfComponents(),
                                        i % a.GetNumberOfComponents())
                         for i in range(n)]).encode()
    n = a.GetNumberOfValues()
    if a.IsA('vtkStringArray'):
        return repr([a.GetValue(i) for i in range(n)]).encode()
    return repr([a.GetVariantValue(i).ToString() for i in range(n)]).encode()


def hash_array(h, a):
    if a is None:
        _update(h, 'null array')
        return
    names = [a.GetComponentName(c) for c in range(a.GetNumberOfComponents())] \
        if a.HasAComponentName() else []
    _update(h, 'array', a.GetName(), a.GetClassName(), a.GetDataType(),
            a.GetNumberOfComponents(), a.GetNumberOfTuples(), names, _array_bytes(a))


def hash_field(h, fd, label):
    if fd is None:
        _update(h, label, None)
        return
    _update(h, label, fd.GetClassName(), fd.GetNumberOfArrays())
    for i in range(fd.GetNumberOfArrays()):
        hash_array(h, fd.GetAbstractArray(i))
    if fd.IsA('vtkDataSetAttributes'):
        # which array is the active Scalars, Vectors, ... (attribute types 0..NUM_ATTRIBUTES)
        active = []
        for t in range(fd.NUM_ATTRIBUTES):
            a = fd.GetAbstractAttribute(t)
            active.append(None if a is None else a.GetName())
        _update(h, 'active', active)


def hash_cells(h, label, cells):
    if cells is None:
        _update(h, label, None)
        return
    _update(h, label, cells.GetNumberOfCells())
    hash_array(h, cells.GetOffsetsArray())
    hash_array(h, cells.GetConnectivityArray())


def hash_dataset(h, ds):
    from vtkmodules.vtkCommonDataModel import vtkDataObject
    _update(h, 'dataset', ds.GetClassName(), ds.GetNumberOfPoints(), ds.GetNumberOfCells())
    if ds.IsA('vtkImageData'):
        m = ds.GetDirectionMatrix()
        _update(h, 'image', ds.GetExtent(), ds.GetOrigin(), ds.GetSpacing(),
                [m.GetElement(i, j) for i in range(3) for j in range(3)])
    elif ds.IsA('vtkRectilinearGrid'):
        _update(h, 'rectilinear', ds.GetExtent())
        for c in (ds.GetXCoordinates(), ds.GetYCoordinates(), ds.GetZCoordinates()):
            hash_array(h, c)
    if ds.IsA('vtkPointSet'):
        points = ds.GetPoints()
        hash_array(h, None if points is None else points.GetData())
    if ds.IsA('vtkStructuredGrid') or ds.IsA('vtkExplicitStructuredGrid'):
        _update(h, 'extent', ds.GetExtent())
    if ds.IsA('vtkPolyData'):
        hash_cells(h, 'verts', ds.GetVerts())
        hash_cells(h, 'lines', ds.GetLines())
        hash_cells(h, 'polys', ds.GetPolys())
        hash_cells(h, 'strips', ds.GetStrips())
    elif ds.IsA('vtkUnstructuredGrid'):
        hash_array(h, ds.GetCellTypesArray())
        hash_cells(h, 'cells', ds.GetCells())
    elif ds.IsA('vtkExplicitStructuredGrid'):
        hash_cells(h, 'cells', ds.GetCells())
    hash_field(h, ds.GetPointData(), 'point data')
    hash_field(h, ds.GetCellData(), 'cell data')


def hash_metadata(h, owner, i):
    from vtkmodules.vtkCommonDataModel import vtkCompositeDataSet
    if owner.HasMetaData(i):
        meta = owner.GetMetaData(i)
        _update(h, 'name', meta.Get(vtkCompositeDataSet.NAME())
                if meta.Has(vtkCompositeDataSet.NAME()) else None)
    else:
        _update(h, 'no metadata')


def hash_object(h, obj):
    from vtkmodules.vtkCommonCore import vtkIndent
    from vtkmodules.vtkCommonDataModel import vtkDataObject
    if obj is None:
        _update(h, 'null')
        return
    _update(h, 'object', obj.GetClassName())
    info = obj.GetInformation()
    if info is not None and info.Has(vtkDataObject.DATA_TIME_STEP()):
        _update(h, 'time', info.Get(vtkDataObject.DATA_TIME_STEP()))
    if obj.IsA('vtkDataSet'):
        hash_dataset(h, obj)
        hash_field(h, obj.GetFieldData(), 'field data')
        return
    if obj.IsA('vtkUniformGridAMR'):
        levels = obj.GetNumberOfLevels()
        _update(h, 'amr', levels, [obj.GetNumberOfDataSets(l) for l in range(levels)])
        overlapping = obj.IsA('vtkOverlappingAMR')
        if overlapping:
            bounds = [0.0] * 6
            obj.GetBounds(bounds)   # (GetOrigin() gives a bare pointer; each grid's own
            _update(h, 'bounds', bounds)   # origin is digested with the grid)
        for level in range(levels):
            if overlapping:
                s = [0.0] * 3
                obj.GetSpacing(level, s)
                _update(h, 'level', level, s, obj.GetRefinementRatio(level))
            for i in range(obj.GetNumberOfDataSets(level)):
                if overlapping:
                    box = obj.GetAMRBox(level, i)
                    lo, hi = [0] * 3, [0] * 3
                    box.GetDimensions(lo, hi)   # (GetLoCorner gives a bare pointer)
                    _update(h, 'box', lo, hi)
                hash_object(h, obj.GetDataSet(level, i))
    elif obj.IsA('vtkPartitionedDataSetCollection'):
        n = obj.GetNumberOfPartitionedDataSets()
        _update(h, 'collection', n)
        assembly = obj.GetDataAssembly()
        _update(h, 'assembly', None if assembly is None else assembly.SerializeToXML(vtkIndent()))
        for i in range(n):
            hash_metadata(h, obj, i)
            hash_object(h, obj.GetPartitionedDataSet(i))
    elif obj.IsA('vtkPartitionedDataSet'):   # vtkMultiPieceDataSet too
        n = obj.GetNumberOfPartitions()
        _update(h, 'partitions', n)
        for i in range(n):
            hash_metadata(h, obj, i)
            hash_object(h, obj.GetPartitionAsDataObject(i))
    elif obj.IsA('vtkMultiBlockDataSet'):
        n = obj.GetNumberOfBlocks()
        _update(h, 'blocks', n)
        for i in range(n):
            hash_metadata(h, obj, i)
            hash_object(h, obj.GetBlock(i))
    elif obj.IsA('vtkCompositeDataSet'):
        it = obj.NewIterator()
        it.SkipEmptyNodesOff()
        it.InitTraversal()
        while not it.IsDoneWithTraversal():
            _update(h, 'leaf', it.GetCurrentFlatIndex())
            hash_object(h, it.GetCurrentDataObject())
            it.GoToNextItem()
    hash_field(h, obj.GetFieldData(), 'field data')


def digest(obj):
    h = hashlib.sha256()
    hash_object(h, obj)
    return h.hexdigest()


def combine(parts):
    h = hashlib.sha256()
    for key in sorted(parts):
        _update(h, key, parts[key])
    return h.hexdigest()
