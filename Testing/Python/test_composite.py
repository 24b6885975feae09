"""Composite and temporal inputs through the sampler and the three rendering models.

pvpython --force-offscreen-rendering test_composite.py <plugin> [case ...]
(builtin session, pvbatch too; optional words pick cases: multiblock nested collection
exodus amr time)

A composite data set is ONE volume: NumberOfPoints is shared over its leaves by mass
(largest remainder of N m_leaf / M), port 0 is one vtkPolyData with the point array
CompositeIndex (the leaf's flat index, vtkCompositeDataIterator::GetCurrentFlatIndex)
and the field arrays LeafCompositeIndex, LeafMass, LeafNumberOfPoints and TotalMass;
port 1 keeps the input's composite structure with rho (Density) in each leaf: on the points
for point data, on the cells for cell data.
Each case builds its data with plain ParaView sources, filters, readers and writers,
computes the exact masses (and moments) in numpy from the data the pipeline hands out,
and checks the sampler and the accumulator (XRay, Illuminant, AttenuatedIlluminant):

1. multiblock of two disjoint Wavelet images (GroupDatasets), ramp transfer function:
   points per leaf = the largest-remainder share of the exact masses (+-1), total = N,
   TotalMass = sum LeafMass (1e-9), LeafMass = numpy exact mass (1e-9), port 1's
   Density x volume = the leaf mass (1e-6, single precision), each point inside its leaf,
   counts in each block's two halves against the exact fractions, X-ray counts over
   each block's pixels = its points; the cloud split by CompositeIndex into a composite
   of point sets gives the same X-ray counts.
   Statistics: z <= 4.5 with the variance s^2 tau / n of the statistic, tau = max(3, the
   statistic's own batch-means autocorrelation time in the leaf): the chains' tau is
   8-20 here, so a fixed tau of 3 would be too tight; composites are stratified samples
   (n_l fixed per leaf), so means are tested against sum_l (n_l / n) E_l.
   Each model of the accumulator, with port 1 as Source: NumberOfPoints = N, TotalMass =
   the sampler's, Estimate finite and >= 0, Intensity in [0, 255]; X-ray Count sums to N
   and sum Estimate x pixel area = TotalMass (1e-9); Illuminant DensitySum totals the
   points' Density and Estimate = DensitySum / Count; attenuated z_max from the grid and
   Estimate within the points' density range.
2. nested multiblock with a null node, an empty grid, an image without the array and a
   surface (no 3-D cells): only the two volumes are sampled, one warning; a composite
   with no volume at all is an error.
3. vtkPartitionedDataSetCollection: two images as partitions of one node and a
   tetrahedral grid in another.
4. Exodus II: two tetrahedral blocks written with vtkExodusIIWriter, read back with
   OpenDataFile (the IOSS reader: a vtkPartitionedDataSetCollection, point array RTData)
   and with the legacy ExodusIIReader (nested vtkMultiBlockDataSet).
5. overlapping AMR (AMRGaussianPulseSource, cell array Gaussian-Pulse; the coarse cells
   a finer level covers have vtkGhostType REFINEDCELL = 8, not HIDDENCELL = 32):
   TotalMass = the mass of the uncovered cells (1e-9) and equals the mass of the AMR
   resampled on one fine image (ResampleToImage at sub-box centres) within the resampling
   error derived below, a boundary half-layer 100x smaller than the mass a twice-counted
   refined region would add; port 1 gives covered cells no density; the sampled mean and
   second moments match the exact ones and the fine image's (4.5 sd).
6. time: four .vti images (inline binary) of a moving Gaussian blob listed in a .pvd:
   the sampler reports the reader's TIME_STEPS, and at each time (animation scene and
   UpdatePipeline(time=t)) its points' mean is the blob's mean at that time (4.5 sd) and
   the X-ray image's centroid follows it.

Every case runs; failures are listed by case; the exit status is 1 if any failed.
"""
import runpy
import sys

if __name__ == '__main__':
    # ParaView's ProgrammableSource runs its preamble (from numpy import *, from
    # ...algorithms import *, del output, ...) in __main__: run the cases in a namespace
    # of their own so that min, max, sum, ... stay Python's.
    runpy.run_path(__file__, run_name='metropolis_composite_cases')
    sys.exit(0)

import math
import os
import shutil
import sys
import tempfile
import time
import traceback

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.util.vtkConstants import VTK_STRING
from vtkmodules.vtkCommonDataModel import (vtkDataObject, vtkImageData,
                                           vtkUnstructuredGrid)
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline
from vtkmodules.vtkFiltersCore import vtkPointDataToCellData

LoadPlugin(sys.argv[1], remote=False, ns=globals())

Z_LIMIT = 4.5   # standard deviations (as TestSampler)
TAU = 3.0       # variance inflation allowed for the chains' autocorrelation
MODELS = ('XRay', 'Illuminant', 'AttenuatedIlluminant')
# Cells that carry no density: vtkDataSetAttributes::DUPLICATECELL (1, another rank's),
# REFINEDCELL (8: covered by a finer AMR level; this is the bit vtkAMRUtilities::BlankCells
# and so AMRGaussianPulseSource set in VTK 9.2 / ParaView 5.11) and HIDDENCELL (32).
NO_DENSITY = 1 | 8 | 32
SCRATCH = tempfile.mkdtemp(prefix='metropolis_composite_')


class CaseFailure(Exception):
    pass


class Checks:
    """Soft assertions: every failed check of a case is recorded, the case goes on."""

    def __init__(self, name):
        self.name = name
        self.failures = []

    def expect(self, condition, message):
        if not condition:
            self.failures.append(message)
            print(f'  FAIL [{self.name}] {message}')
        return bool(condition)

    def require(self, condition, message):
        """A check the rest of the case depends on."""
        if not self.expect(condition, message):
            raise CaseFailure(message)


# ---------------------------------------------------------------------------------------
# Pipeline access (builtin session: the client-side objects are the data)

def data_of(proxy, port=0, time=None):
    """The proxy's output data object after an update (not a copy: read it at once)."""
    if time is None:
        proxy.UpdatePipeline()
    else:
        proxy.UpdatePipeline(time=time)
    return proxy.GetClientSideObject().GetOutputDataObject(port)


class MessageCatcher:
    """Counts the warnings and errors one algorithm emits (VTK invokes WarningEvent /
    ErrorEvent on the object when someone observes it, instead of printing)."""

    def __init__(self, proxy):
        self.warnings, self.errors = [], []
        algorithm = proxy.GetClientSideObject()

        @calldata_type(VTK_STRING)
        def on_warning(obj, event, text):
            self.warnings.append(text)

        @calldata_type(VTK_STRING)
        def on_error(obj, event, text):
            self.errors.append(text)

        self._keep = (on_warning, on_error)
        algorithm.AddObserver('WarningEvent', on_warning)
        algorithm.AddObserver('ErrorEvent', on_error)


def leaves(composite):
    """[(flat index, data set)] in iterator order (null nodes skipped, counted)."""
    result = []
    it = composite.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        result.append((it.GetCurrentFlatIndex(), it.GetCurrentDataObject()))
        it.GoToNextItem()
    return result


def field_array(data, name):
    a = data.GetFieldData().GetArray(name)
    if a is None:
        return None
    return np.array([a.GetValue(i) for i in range(a.GetNumberOfTuples() *
                                                  a.GetNumberOfComponents())])


def field_scalar(data, name):
    a = field_array(data, name)
    return None if a is None or len(a) == 0 else float(a[0])


def point_array(data, name):
    a = data.GetPointData().GetArray(name)
    return None if a is None else vtk_to_numpy(a).copy()


def time_steps(proxy):
    info = proxy.GetClientSideObject().GetOutputInformation(0)
    key = vtkStreamingDemandDrivenPipeline.TIME_STEPS()
    return [info.Get(key, i) for i in range(info.Length(key))] if info.Has(key) else []


# ---------------------------------------------------------------------------------------
# Exact masses and moments in numpy (pre-classification; identity / ramp functions)

def ramp(lo, hi):
    """A piecewise-linear transfer function from 0 at lo to 1 at hi, clamped."""
    return [lo, 0.0, 0.5, 0.0, hi, 1.0, 0.5, 0.0]


def evaluate(tf, values):
    xs, ys = tf[0::4], tf[1::4]
    return np.interp(values, xs, ys)   # linear between nodes (midpoint 0.5, sharpness 0),
                                       # clamped beyond: vtkPiecewiseFunction's values


def has_3d_cells(ds):
    if ds is None or ds.GetNumberOfCells() == 0:
        return False
    if isinstance(ds, vtkImageData):
        return ds.GetDataDimension() == 3
    types = vtk_to_numpy(ds.GetCellTypesArray()) if isinstance(ds, vtkUnstructuredGrid) \
        else np.array([ds.GetCellType(i) for i in range(ds.GetNumberOfCells())])
    return bool(np.isin(types, (10, 11, 12, 13, 14)).any())


def image_axes(image, cells=True):
    """Cell-centre (or point) coordinates along x, y, z of an image."""
    o, s = image.GetOrigin(), image.GetSpacing()
    e = image.GetExtent()
    return [o[a] + s[a] * (np.arange(e[2 * a], e[2 * a + 1] + (0 if cells else 1)) +
                           (0.5 if cells else 0.0)) for a in range(3)]


def visible_cells(ds):
    ghosts = ds.GetCellData().GetArray('vtkGhostType')
    n = ds.GetNumberOfCells()
    if ghosts is None:
        return np.ones(n, bool)
    return (vtk_to_numpy(ghosts).astype(np.int64) & NO_DENSITY) == 0


def tet_geometry(ds):
    """(volumes, point ids n x 4, centroids) of an all-tetrahedra unstructured grid."""
    types = vtk_to_numpy(ds.GetCellTypesArray())
    if not np.all(types == 10):
        raise CaseFailure(f'expected tetrahedra only, got cell types {np.unique(types)}')
    cells = ds.GetCells()
    offsets = vtk_to_numpy(cells.GetOffsetsArray()).astype(np.int64)
    connectivity = vtk_to_numpy(cells.GetConnectivityArray()).astype(np.int64)
    ids = np.stack([connectivity[offsets[:-1] + k] for k in range(4)], axis=1)
    p = vtk_to_numpy(ds.GetPoints().GetData()).astype(np.float64)[ids]
    vol = np.abs(np.einsum('ij,ij->i', p[:, 1] - p[:, 0],
                           np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]))) / 6.0
    return vol, ids, p.mean(axis=1)


def cell_masses(ds, association, name, tf):
    """(mass of each cell, cell centres, cell volumes); hidden/duplicate cells weigh 0."""
    data = ds.GetPointData() if association == 'POINTS' else ds.GetCellData()
    scalars = vtk_to_numpy(data.GetArray(name)).astype(np.float64)
    if scalars.ndim > 1:
        scalars = np.linalg.norm(scalars, axis=1)
    rho = evaluate(tf, scalars)
    if isinstance(ds, vtkImageData):
        nx, ny, nz = ds.GetDimensions()
        volume = float(np.prod(ds.GetSpacing()))
        if association == 'POINTS':
            r = rho.reshape(nz, ny, nx)
            mean = sum(r[c:nz - 1 + c, b:ny - 1 + b, a:nx - 1 + a]
                       for a in (0, 1) for b in (0, 1) for c in (0, 1)) / 8.0
            mean = mean.ravel()
        else:
            mean = rho
        xs, ys, zs = image_axes(ds)
        zz, yy, xx = np.meshgrid(zs, ys, xs, indexing='ij')
        centres = np.stack([xx.ravel(), yy.ravel(), zz.ravel()], axis=1)
        volumes = np.full(len(mean), volume)
    else:
        volumes, ids, centres = tet_geometry(ds)
        mean = rho[ids].mean(axis=1) if association == 'POINTS' else rho
    masses = mean * volumes * visible_cells(ds)
    return masses, centres, volumes


def leaf_mass(ds, association, name, tf):
    return float(cell_masses(ds, association, name, tf)[0].sum())


def largest_remainder(n, masses):
    masses = np.asarray(masses, dtype=np.float64)
    quota = n * masses / masses.sum()
    share = np.floor(quota).astype(np.int64)
    order = np.argsort(-(quota - share), kind='stable')
    share[order[:n - share.sum()]] += 1
    return share, quota


def hat_weights(x):
    """Integrals of 1, x, x^2 times the 1-D hat functions on the nodes x (exact: 2-point
    Gauss on each interval, the integrands are cubic)."""
    w = np.zeros((3, len(x)))
    g = np.array([0.5 - 0.5 / math.sqrt(3.0), 0.5 + 0.5 / math.sqrt(3.0)])
    for k in range(len(x) - 1):
        h = x[k + 1] - x[k]
        for t in g:
            xq = x[k] + t * h
            for p in range(3):
                w[p, k] += 0.5 * h * xq ** p * (1.0 - t)
                w[p, k + 1] += 0.5 * h * xq ** p * t
    return w


def trilinear_moments(image, rho):
    """Mass, mean and covariance of the trilinear interpolant of point densities rho on
    an image (pre-classification), exactly."""
    nx, ny, nz = image.GetDimensions()
    f = rho.reshape(nz, ny, nx)
    wx, wy, wz = (hat_weights(a) for a in image_axes(image, cells=False))
    W = (wx, wy, wz)

    def integral(px, py, pz):
        return float(np.einsum('kji,i,j,k->', f, W[0][px], W[1][py], W[2][pz]))

    mass = integral(0, 0, 0)
    e = np.eye(3, dtype=int)
    mean = np.array([integral(*e[a]) for a in range(3)]) / mass
    second = np.empty((3, 3))
    for a in range(3):
        for b in range(3):
            second[a, b] = integral(*(e[a] + e[b])) / mass
    return mass, mean, second - np.outer(mean, mean)


def box_moments(masses, centres, sizes):
    """Mass, mean, covariance of a density constant on axis-aligned boxes."""
    mass = masses.sum()
    mean = (masses[:, None] * centres).sum(axis=0) / mass
    d = centres - mean
    cov = np.einsum('i,ij,ik->jk', masses, d, d) / mass
    cov += np.diag((masses[:, None] * sizes ** 2 / 12.0).sum(axis=0) / mass)
    return mass, mean, cov


def batch_tau(values):
    """Integrated autocorrelation time of each column of values along the output order (the
    chains write their points one after the other), by batch means: batches of
    floor(sqrt(n)) consecutive points, tau = b Var(batch means) / Var, at least 1."""
    values = np.asarray(values, dtype=np.float64).reshape(len(values), -1)
    n = len(values)
    b = max(1, int(math.sqrt(n)))
    k = n // b
    if k < 2:
        return np.full(values.shape[1], np.inf)
    var = values.var(axis=0)
    means = values[:k * b].reshape(k, b, -1).mean(axis=1)
    with np.errstate(divide='ignore', invalid='ignore'):
        tau = np.where(var > 0, b * means.var(axis=0) / np.where(var > 0, var, 1), 1.0)
    return np.maximum(tau, 1.0)


def stratified_z(values, index, targets):
    """z-scores of the mean of values (n x k) against sum_l (n_l / n) targets[l]: the
    points of a composite are a stratified sample (n_l fixed per leaf), so the variance of
    the mean is sum_l (n_l / n)^2 s_l^2 tau_l / n_l, tau_l = max(TAU, batch-means tau of
    the leaf's values). Returns (z, target, measured taus per leaf)."""
    values = np.asarray(values, dtype=np.float64).reshape(len(values), -1)
    n = len(values)
    target = np.zeros(values.shape[1])
    var = np.zeros(values.shape[1])
    taus = {}
    for key, t in targets.items():
        v = values[index == key]
        if len(v) == 0:
            continue
        taus[key] = batch_tau(v)
        target += len(v) / n * np.asarray(t, dtype=np.float64).ravel()
        var += (len(v) / n) ** 2 * v.var(axis=0) * np.maximum(taus[key], TAU) / len(v)
    sd = np.sqrt(var)
    with np.errstate(divide='ignore', invalid='ignore'):
        z = np.abs(values.mean(axis=0) - target) / sd
    return np.nan_to_num(z, nan=0.0, posinf=np.inf), target, taus, sd


def second_moments(points, c):
    """The six products (x-c)_i (x-c)_j, i <= j, of each point."""
    d = points - c
    return np.stack([d[:, i] * d[:, j] for i in range(3) for j in range(i, 3)], axis=1)


def upper(matrix):
    return np.array([matrix[i, j] for i in range(3) for j in range(i, 3)])


# ---------------------------------------------------------------------------------------
# The shared checks

def sampled_cloud(checks, sampler, n, expected):
    """Port 0 against the expected leaves {flat index: (mass, bounds)}; returns the points,
    their CompositeIndex and the cloud."""
    cloud = data_of(sampler, 0)
    checks.require(cloud is not None and cloud.IsA('vtkPolyData'),
                   f'port 0 is one vtkPolyData (got '
                   f'{cloud.GetClassName() if cloud else None})')
    checks.require(cloud.GetNumberOfPoints() == n,
                   f'{cloud.GetNumberOfPoints()} points, NumberOfPoints is {n}')
    points = vtk_to_numpy(cloud.GetPoints().GetData()).astype(np.float64)
    total = field_scalar(cloud, 'TotalMass')
    masses = np.array([expected[k][0] for k in sorted(expected)])
    checks.expect(total is not None and abs(total - masses.sum()) <= 1e-9 * masses.sum(),
                  f'TotalMass {total} != exact sum of leaf masses {masses.sum()}')
    index = point_array(cloud, 'CompositeIndex')
    checks.require(index is not None, 'point array CompositeIndex')
    index = index.astype(np.int64).ravel()
    leaf_index = field_array(cloud, 'LeafCompositeIndex')
    leaf_mass = field_array(cloud, 'LeafMass')
    leaf_n = field_array(cloud, 'LeafNumberOfPoints')
    for name, a in (('LeafCompositeIndex', leaf_index), ('LeafMass', leaf_mass),
                    ('LeafNumberOfPoints', leaf_n)):
        checks.require(a is not None, f'field array {name}')
        checks.expect(len(a) == len(expected),
                      f'{name} has {len(a)} tuples, {len(expected)} leaves are sampled')
    checks.expect(sorted(leaf_index.astype(int).tolist()) == sorted(expected),
                  f'LeafCompositeIndex {leaf_index.tolist()} != sampled leaves '
                  f'{sorted(expected)}')
    if total is not None:
        checks.expect(abs(leaf_mass.sum() - total) <= 1e-9 * total,
                      f'sum LeafMass {leaf_mass.sum()} != TotalMass {total}')
    share, quota = largest_remainder(n, masses)
    checks.expect(set(np.unique(index).tolist()) <= set(expected),
                  f'CompositeIndex values {np.unique(index).tolist()} outside the sampled '
                  f'leaves {sorted(expected)}')
    reported = dict(zip(leaf_index.astype(int).tolist(), zip(leaf_mass, leaf_n)))
    for k, key in enumerate(sorted(expected)):
        m, bounds = expected[key]
        count = int((index == key).sum())
        checks.expect(abs(count - share[k]) <= 1 and abs(count - quota[k]) < 1.0 + 1e-9,
                      f'leaf {key}: {count} points, largest-remainder share of the exact '
                      f'masses is {share[k]} (quota {quota[k]:.3f})')
        if key in reported:
            checks.expect(abs(reported[key][0] - m) <= 1e-9 * m,
                          f'leaf {key}: LeafMass {reported[key][0]} != exact {m}')
            checks.expect(int(reported[key][1]) == count,
                          f'leaf {key}: LeafNumberOfPoints {reported[key][1]} != its '
                          f'{count} points')
        inside = points[index == key]
        if len(inside) and bounds is not None:
            pad = 1e-5 * max(1.0, max(abs(b) for b in bounds))
            lo = np.array(bounds[0::2]) - pad
            hi = np.array(bounds[1::2]) + pad
            checks.expect(np.all((inside >= lo) & (inside <= hi)),
                          f'leaf {key}: points outside the leaf bounds {bounds}')
    density = point_array(cloud, 'Density')
    checks.expect(density is not None and density.min() > 0.0,
                  'point array Density, positive')
    print(f'  {n} points over leaves {sorted(expected)}: counts '
          f'{[int((index == key).sum()) for key in sorted(expected)]}, shares '
          f'{share.tolist()}, TotalMass {total}, ESS '
          f'{field_scalar(cloud, "EffectiveSampleSize")}')
    return points, index, cloud


def port_cell_means(leaf, association):
    """Port 1's Density as cell means: itself for cell data; for point data (rho at the
    vertices, pre-classified) the mean over each cell's corners, which is the exact mean of
    the trilinear (voxel) or linear (tetrahedron) interpolant."""
    if association == 'CELLS':
        if leaf.GetPointData().GetArray('Density') is not None:
            raise CaseFailure('port 1 has a point Density for cell data')
        return vtk_to_numpy(leaf.GetCellData().GetArray('Density')).astype(np.float64)
    if leaf.GetCellData().GetArray('Density') is not None:
        raise CaseFailure('port 1 has a cell Density for pre-classified point data')
    averaging = vtkPointDataToCellData()
    averaging.SetInputData(leaf)
    averaging.Update()
    return vtk_to_numpy(averaging.GetOutput().GetCellData().GetArray('Density')).astype(
        np.float64)


def density_field(checks, sampler, source, expected, association, name, tf):
    """Port 1: the input's composite structure, with rho (Density) at the points for point
    data and at the cells for cell data; its cell means x cell volume = the leaf mass over
    the cells that carry density, and port 1 marks the others in vtkGhostType as the input
    does (REFINEDCELL, HIDDENCELL), which the accumulator leaves out."""
    field = data_of(sampler, 1)
    checks.require(field is not None and field.GetClassName() == source.GetClassName(),
                   f'port 1 is a {source.GetClassName()} (got '
                   f'{field.GetClassName() if field else None})')
    got = dict(leaves(field))
    want = dict(leaves(source))
    checks.expect(sorted(got) == sorted(want),
                  f'port 1 leaves {sorted(got)} != input leaves {sorted(want)}')
    for key, (m, _) in expected.items():
        leaf = got.get(key)
        data = (leaf.GetCellData() if association == 'CELLS' else leaf.GetPointData()) \
            if leaf is not None else None
        if not checks.expect(data is not None and data.GetArray('Density') is not None,
                             f'port 1 leaf {key} has a {association.lower()[:-1]} array '
                             f'Density'):
            continue
        d = port_cell_means(leaf, association)
        _, _, volumes = cell_masses(want[key], association, name, tf)
        vis = visible_cells(want[key])
        checks.expect(abs((d * volumes * vis).sum() - m) <= 1e-6 * m,
                      f'port 1 leaf {key}: sum Density x volume {(d * volumes * vis).sum()} '
                      f'!= mass {m}')
        if not vis.all():
            checks.expect(np.array_equal(visible_cells(leaf), vis),
                          f'port 1 leaf {key}: vtkGhostType does not mark the cells covered '
                          f'by a finer level (REFINEDCELL) or hidden as the input does')
    return field


def images(checks, sampler, n, total, resolution=None):
    """The three models with the composite density field as Source; returns the X-ray
    image's arrays."""
    cloud_density = point_array(data_of(sampler, 0), 'Density')
    xray = None
    for model in MODELS:
        extra = {}
        if resolution:
            extra['Resolution'] = resolution
        acc = ParticleImageAccumulator(Input=OutputPort(sampler, 0),
                                       Source=OutputPort(sampler, 1),
                                       RenderingModel=model, **extra)
        try:
            image = data_of(acc)
            if not checks.expect(image is not None and image.GetNumberOfPoints() > 0,
                                 f'{model}: an image'):
                continue
            got_n = field_scalar(image, 'NumberOfPoints')
            checks.expect(got_n == n, f'{model}: field NumberOfPoints {got_n} != {n}')
            got_m = field_scalar(image, 'TotalMass')
            checks.expect(got_m is not None and abs(got_m - total) <= 1e-12 * total,
                          f'{model}: field TotalMass {got_m} != the sampler\'s {total}')
            estimate = point_array(image, 'Estimate')
            intensity = point_array(image, 'Intensity')
            checks.expect(estimate is not None and np.all(np.isfinite(estimate)) and
                          estimate.min() >= 0.0 and estimate.max() > 0.0,
                          f'{model}: Estimate finite, >= 0, not all 0')
            checks.expect(intensity is not None and np.all(np.isfinite(intensity)) and
                          0.0 <= intensity.min() and intensity.max() <= 255.0,
                          f'{model}: Intensity in [0, 255]')
            du, dv = image.GetSpacing()[:2]
            zmax = image.GetFieldData().GetAbstractArray('ZMaxSource')
            print(f'  {model}: {image.GetDimensions()[:2]} pixels, max Estimate '
                  f'{estimate.max():.4g}, z_max from '
                  f'{zmax.GetValue(0) if zmax is not None else None}')
            if model == 'XRay':
                count = point_array(image, 'Count')
                checks.expect(count is not None and int(count.sum()) == n,
                              f'XRay: Count sums to {None if count is None else count.sum()}'
                              f', not {n}')
                checks.expect(abs(estimate.sum() * du * dv - total) <= 1e-9 * total,
                              f'XRay: sum Estimate x pixel area {estimate.sum() * du * dv} '
                              f'!= TotalMass {total}')
                xray = dict(count=count, origin=image.GetOrigin(),
                            spacing=image.GetSpacing(), dims=image.GetDimensions())
            elif model == 'Illuminant':
                count = point_array(image, 'Count')
                dsum = point_array(image, 'DensitySum')
                checks.expect(count is not None and int(count.sum()) == n,
                              f'Illuminant: Count does not sum to {n}')
                checks.expect(dsum is not None and abs(dsum.sum() - cloud_density.sum())
                              <= 1e-6 * cloud_density.sum(),
                              'Illuminant: DensitySum totals the points\' Density')
                if count is not None and dsum is not None:
                    hit = count > 0
                    checks.expect(np.allclose(estimate[hit], dsum[hit] / count[hit],
                                              rtol=1e-9), 'Illuminant: Estimate = mean rho')
            else:
                source = image.GetFieldData().GetAbstractArray('ZMaxSource')
                checks.expect(source is not None and source.GetValue(0).startswith('Grid'),
                              'AttenuatedIlluminant: z_max from the composite grid (got '
                              f'{source.GetValue(0) if source else None})')
                weight = point_array(image, 'WeightSum')
                checks.expect(weight is not None and np.all(np.isfinite(weight)),
                              'AttenuatedIlluminant: WeightSum finite')
                if weight is not None:
                    hit = weight > 0
                    lo, hi = cloud_density.min(), cloud_density.max()
                    checks.expect(np.all(estimate[hit] >= lo * (1 - 1e-6)) and
                                  np.all(estimate[hit] <= hi * (1 + 1e-6)),
                                  'AttenuatedIlluminant: Estimate within the points\' '
                                  'density range')
        finally:
            Delete(acc)
    return xray


def pixel_centres(xray):
    nx, ny = xray['dims'][:2]
    u = xray['origin'][0] + xray['spacing'][0] * np.arange(nx)
    v = xray['origin'][1] + xray['spacing'][1] * np.arange(ny)
    return np.meshgrid(u, v, indexing='xy')


def composite_expectations(source, association, name, tf):
    expected = {}
    for key, leaf in leaves(source):
        if has_3d_cells(leaf) and ((leaf.GetPointData() if association == 'POINTS'
                                    else leaf.GetCellData()).GetArray(name) is not None):
            expected[key] = (leaf_mass(leaf, association, name, tf), leaf.GetBounds())
    return expected


def array_range(source, association, name):
    lo, hi = math.inf, -math.inf
    for _, leaf in leaves(source):
        data = leaf.GetPointData() if association == 'POINTS' else leaf.GetCellData()
        a = data.GetArray(name) if leaf is not None else None
        if a is not None and a.GetNumberOfTuples():
            r = a.GetRange(-1)
            lo, hi = min(lo, r[0]), max(hi, r[1])
    return lo, hi


def standard_case(checks, source_proxy, association, name, n, seed, resolution=None,
                  tf=None):
    """Sampler + port 1 + three models; returns what later checks need."""
    source = data_of(source_proxy)
    if tf is None:
        lo, hi = array_range(source, association, name)
        tf = ramp(lo, hi)
    expected = composite_expectations(source, association, name, tf)
    checks.require(len(expected) >= 2, f'the data have {len(expected)} sampled leaves')
    function = CreatePiecewiseFunction(Points=tf)
    sampler = MetropolisPointSampler(Input=source_proxy, Scalars=[association, name],
                                     TransferFunction=function, NumberOfPoints=n,
                                     Seed=seed)
    catcher = MessageCatcher(sampler)
    points, index, cloud = sampled_cloud(checks, sampler, n, expected)
    checks.expect(not catcher.errors, f'sampler errors: {catcher.errors}')
    total = field_scalar(cloud, 'TotalMass')
    density_field(checks, sampler, source, expected, association, name, tf)
    xray = images(checks, sampler, n, total, resolution=resolution)
    return dict(source=source, sampler=sampler, expected=expected, points=points,
                index=index, tf=tf, xray=xray, catcher=catcher, total=total)


def halves_check(checks, leaf, points, association, name, tf, axis, label):
    """Counts in the two halves of a leaf (split at a cell face along axis) against the
    exact mass fractions: z = |k - n p| / sqrt(n p (1 - p) tau)."""
    masses, centres, _ = cell_masses(leaf, association, name, tf)
    b = leaf.GetBounds()
    if isinstance(leaf, vtkImageData):
        s, o, e = leaf.GetSpacing()[axis], leaf.GetOrigin()[axis], leaf.GetExtent()
        cut = o + s * ((e[2 * axis] + e[2 * axis + 1]) // 2)
    else:
        cut = 0.5 * (b[2 * axis] + b[2 * axis + 1])
    lower = centres[:, axis] < cut
    if not isinstance(leaf, vtkImageData):
        # tetrahedra straddling the cut: the cut is a plane of the mesh (checked)
        _, ids, _ = tet_geometry(leaf)
        x = vtk_to_numpy(leaf.GetPoints().GetData()).astype(np.float64)[ids][:, :, axis]
        straddle = (x.min(axis=1) < cut - 1e-9) & (x.max(axis=1) > cut + 1e-9)
        checks.require(not straddle.any(), f'{label}: the cut is not a mesh plane')
    p = masses[lower].sum() / masses.sum()
    n = len(points)
    below = points[:, axis] < cut
    k = int(below.sum())
    z, _, taus, _ = stratified_z(below, np.zeros(n, int), {0: p})
    z, tau = float(z[0]), float(taus[0][0])
    print(f'  {label}: {k} of {n} below {["x", "y", "z"][axis]} = {cut:g}, expected '
          f'{n * p:.1f} (z = {z:.2f} with tau max(3, {tau:.2f}))')
    checks.expect(z <= Z_LIMIT, f'{label}: half counts {k} vs {n * p:.1f}, z = {z:.2f}')


# ---------------------------------------------------------------------------------------
# The cases

def case_multiblock(checks):
    a = Wavelet(WholeExtent=[0, 10, 0, 8, 0, 6])
    b = Wavelet(WholeExtent=[13, 21, -4, 4, 0, 8])
    group = GroupDatasets(Input=[a, b])
    n = 60000
    r = standard_case(checks, group, 'POINTS', 'RTData', n, seed=11, resolution=[42, 24])
    source, points, index = r['source'], r['points'], r['index']
    checks.require(source.IsA('vtkMultiBlockDataSet'), 'GroupDatasets gives a multiblock')
    for key, leaf in leaves(source):
        mine = points[index == key]
        if len(mine):
            halves_check(checks, leaf, mine, 'POINTS', 'RTData', r['tf'], 0,
                         f'leaf {key} halves in x')
            halves_check(checks, leaf, mine, 'POINTS', 'RTData', r['tf'], 2,
                         f'leaf {key} halves in z')
    # X-ray looking down z: block a covers x in [0, 10], b [13, 21]; pixel columns with
    # centres below 11.5 hold exactly a's points.
    if r['xray'] is not None:
        u, _ = pixel_centres(r['xray'])
        count = r['xray']['count'].reshape(u.shape)
        first = leaves(source)[0][0]
        k = int(count[u < 11.5].sum())
        checks.expect(k == int((index == first).sum()),
                      f'XRay: {k} counts over block {first}, it has '
                      f'{int((index == first).sum())} points')
    # A composite of point sets: the same cloud split by CompositeIndex into two blocks
    # (each keeps the cloud's field data) makes the same X-ray image, count for count.
    keys = sorted(r['expected'])
    parts = []
    for key in keys:
        part = Threshold(Input=OutputPort(r['sampler'], 0), Scalars=['POINTS', 'CompositeIndex'],
                         LowerThreshold=key - 0.5, UpperThreshold=key + 0.5,
                         ThresholdMethod='Between')
        parts.append(part)
    split = GroupDatasets(Input=parts)
    blocks = [leaf.GetNumberOfPoints() for _, leaf in leaves(data_of(split))]
    checks.expect(sum(blocks) == n, f'the split cloud has {blocks} points')
    acc = ParticleImageAccumulator(Input=split, Source=OutputPort(r['sampler'], 1),
                                   RenderingModel='XRay', Resolution=[42, 24])
    image = data_of(acc)
    count = point_array(image, 'Count') if image is not None else None
    checks.expect(count is not None and r['xray'] is not None and
                  np.array_equal(count, r['xray']['count']),
                  'XRay of the cloud split into a composite of point sets differs from the '
                  'whole cloud\'s')
    checks.expect(image is not None and field_scalar(image, 'NumberOfPoints') == n,
                  'XRay of the split cloud: NumberOfPoints')


PROGRAMMABLE_HELPERS = r'''
import numpy as np
from vtkmodules.vtkCommonDataModel import (vtkImageData, vtkMultiBlockDataSet,
    vtkPartitionedDataSet, vtkPartitionedDataSetCollection, vtkUnstructuredGrid)
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
from vtkmodules.vtkFiltersSources import vtkSphereSource
from vtkmodules.util.numpy_support import numpy_to_vtk

def field(x, y, z):
    return 0.2 + (x - 1.0) ** 2 + 0.5 * np.sin(y) ** 2 + 0.3 * z

def add(data, name, values):
    a = numpy_to_vtk(np.ascontiguousarray(values, dtype=np.float64), deep=1)
    a.SetName(name)
    data.GetPointData().AddArray(a)

def image(dims, origin, spacing, name='Scalar'):
    im = vtkImageData()
    im.SetDimensions(dims); im.SetOrigin(origin); im.SetSpacing(spacing)
    z, y, x = np.meshgrid(*[origin[a] + spacing[a] * np.arange(dims[a]) for a in (2, 1, 0)],
                          indexing='ij')
    if name:
        add(im, name, field(x, y, z).ravel())
    add(im, 'Other', np.ones(x.size))
    return im

def tetrahedra(dims, origin, spacing, name='Scalar'):
    t = vtkDataSetTriangleFilter()
    t.SetInputData(image(dims, origin, spacing, name))
    t.Update()
    ug = vtkUnstructuredGrid()
    ug.ShallowCopy(t.GetOutput())
    return ug

def surface(name='Scalar'):
    s = vtkSphereSource(); s.SetCenter(0.5, 0.5, 0.5); s.SetRadius(0.4); s.Update()
    p = s.GetOutput()
    x = np.array([p.GetPoint(i) for i in range(p.GetNumberOfPoints())])
    add(p, name, field(x[:, 0], x[:, 1], x[:, 2]))
    return p
'''


def programmable(kind, body):
    return ProgrammableSource(OutputDataSetType=kind, Script=PROGRAMMABLE_HELPERS + body)


NESTED = r'''
inner = vtkMultiBlockDataSet()
inner.SetNumberOfBlocks(5)
inner.SetBlock(0, None)                                      # a null node
inner.SetBlock(1, vtkUnstructuredGrid())                     # an empty grid
inner.SetBlock(2, image((6, 6, 6), (0.0, 3.0, 0.0), (0.2, 0.2, 0.2), name=None))  # no array
deeper = vtkMultiBlockDataSet()
deeper.SetBlock(0, image((9, 7, 5), (3.0, 0.0, 0.0), (0.25, 0.25, 0.25)))
inner.SetBlock(3, deeper)
inner.SetBlock(4, surface())                                 # no 3-D cells
root = vtkMultiBlockDataSet()
root.SetBlock(0, image((11, 6, 6), (0.0, 0.0, 0.0), (0.2, 0.2, 0.2)))
root.SetBlock(1, inner)
self.GetOutputDataObject(0).ShallowCopy(root)
'''

NO_VOLUME = r'''
root = vtkMultiBlockDataSet()
root.SetBlock(0, image((6, 6, 6), (0.0, 0.0, 0.0), (0.2, 0.2, 0.2), name=None))
root.SetBlock(1, vtkUnstructuredGrid())
root.SetBlock(2, surface())
self.GetOutputDataObject(0).ShallowCopy(root)
'''


def case_nested(checks):
    n = 30000
    nested = programmable('vtkMultiblockDataSet', NESTED)
    tf = [0.0, 0.0, 0.5, 0.0, 10.0, 10.0, 0.5, 0.0]   # identity on [0, 10] (field < 5)
    r = standard_case(checks, nested, 'POINTS', 'Scalar', n, seed=5, tf=tf)
    structure = [(k, leaf.GetClassName(), has_3d_cells(leaf),
                  leaf.GetPointData().GetArray('Scalar') is not None)
                 for k, leaf in leaves(r['source'])]
    print(f'  leaves (flat index, type, 3-D cells, has Scalar): {structure}')
    checks.expect(len(r['catcher'].warnings) == 1,
                  f'one warning for the skipped leaves, got {len(r["catcher"].warnings)}: '
                  f'{r["catcher"].warnings}')
    for text in r['catcher'].warnings:
        print(f'  warning: {text.strip()[:300]}')
    for key, leaf in leaves(r['source']):
        mine = r['points'][r['index'] == key]
        if len(mine):
            halves_check(checks, leaf, mine, 'POINTS', 'Scalar', tf, 0,
                         f'leaf {key} halves in x')
    # Nothing to sample at all: an error, an empty cloud, no crash.
    empty = programmable('vtkMultiblockDataSet', NO_VOLUME)
    sampler = MetropolisPointSampler(Input=empty, Scalars=['POINTS', 'Scalar'],
                                     TransferFunction=CreatePiecewiseFunction(Points=tf),
                                     NumberOfPoints=1000, Seed=1)
    catcher = MessageCatcher(sampler)
    cloud = data_of(sampler, 0)
    checks.expect(len(catcher.errors) >= 1, 'a composite without a volume is an error')
    checks.expect(cloud is None or cloud.GetNumberOfPoints() == 0,
                  'a composite without a volume gives no points')
    for text in catcher.errors[:1]:
        print(f'  error (expected): {text.strip()[:300]}')


COLLECTION = r'''
collection = vtkPartitionedDataSetCollection()
first = vtkPartitionedDataSet()
first.SetPartition(0, image((6, 9, 7), (0.0, 0.0, 0.0), (0.25, 0.25, 0.25)))
first.SetPartition(1, image((6, 9, 7), (1.25, 0.0, 0.0), (0.25, 0.25, 0.25)))
second = vtkPartitionedDataSet()
second.SetPartition(0, tetrahedra((7, 5, 6), (0.0, 3.0, 0.0), (0.5, 0.5, 0.5)))
collection.SetPartitionedDataSet(0, first)
collection.SetPartitionedDataSet(1, second)
self.GetOutputDataObject(0).ShallowCopy(collection)
'''


def case_collection(checks):
    n = 40000
    pdc = programmable('vtkPartitionedDataSetCollection', COLLECTION)
    r = standard_case(checks, pdc, 'POINTS', 'Scalar', n, seed=9,
                      tf=[0.0, 0.0, 0.5, 0.0, 20.0, 20.0, 0.5, 0.0])
    checks.require(r['source'].IsA('vtkPartitionedDataSetCollection'), 'a collection')
    print(f'  leaves: {[(k, l.GetClassName()) for k, l in leaves(r["source"])]}')
    for key, leaf in leaves(r['source']):
        mine = r['points'][r['index'] == key]
        if len(mine):
            halves_check(checks, leaf, mine, 'POINTS', 'Scalar', r['tf'], 1,
                         f'leaf {key} halves in y')


def exodus_file():
    from vtkmodules.vtkIOExodus import vtkExodusIIWriter
    wavelet = Wavelet(WholeExtent=[0, 8, 0, 8, 0, 8])
    parts = []
    for invert in (1, 0):   # x <= 4.5 and x >= 4.5, then tetrahedra
        clip = Clip(Input=wavelet, ClipType='Plane', Invert=invert)
        clip.ClipType.Origin = [4.5, 0, 0]
        clip.ClipType.Normal = [1, 0, 0]
        parts.append(Tetrahedralize(Input=clip))
    group = GroupDatasets(Input=parts)
    name = os.path.join(SCRATCH, 'two_blocks.exo')
    writer = vtkExodusIIWriter()
    writer.SetFileName(name)
    writer.SetInputData(data_of(group))
    writer.WriteAllTimeStepsOff()
    if not writer.Write():
        raise CaseFailure('vtkExodusIIWriter failed')
    return name


def case_exodus(checks):
    name = exodus_file()
    reader = OpenDataFile(name)
    data = data_of(reader)
    print(f'  OpenDataFile -> {reader.GetXMLName()}: {data.GetClassName()}, leaves '
          f'{[(k, l.GetClassName(), l.GetNumberOfCells()) for k, l in leaves(data)]}, '
          f'point arrays {reader.PointData.keys()}, cell arrays {reader.CellData.keys()}')
    checks.require(reader.PointData.GetArray('RTData') is not None,
                   'RTData survives as a nodal variable')
    r = standard_case(checks, reader, 'POINTS', 'RTData', 40000, seed=13)
    for key, leaf in leaves(r['source']):
        mine = r['points'][r['index'] == key]
        if len(mine):
            halves_check(checks, leaf, mine, 'POINTS', 'RTData', r['tf'], 2,
                         f'leaf {key} halves in z')
    # The legacy reader: a nested multiblock (Element Blocks, empty set blocks).
    legacy = ExodusIIReader(FileName=name)
    legacy.PointVariables = ['RTData']
    data = data_of(legacy)
    print(f'  ExodusIIReader: {data.GetClassName()}, leaves '
          f'{[(k, l.GetClassName()) for k, l in leaves(data)]}')
    expected = composite_expectations(data, 'POINTS', 'RTData', r['tf'])
    sampler = MetropolisPointSampler(Input=legacy, Scalars=['POINTS', 'RTData'],
                                     TransferFunction=CreatePiecewiseFunction(
                                         Points=r['tf']), NumberOfPoints=20000, Seed=13)
    sampled_cloud(checks, sampler, 20000, expected)
    a = sorted(m for m, _ in expected.values())
    b = sorted(m for m, _ in r['expected'].values())
    checks.expect(np.allclose(a, b, rtol=1e-9), f'both readers give the same masses {a} {b}')


def case_amr(checks):
    n = 80000
    pulse = AMRGaussianPulseSource(Dimension='3D', RefinementRatio='2', RootSpacing=0.5,
                                   PulseAmplitude=1.0, XPulseOrigin=-0.5, YPulseOrigin=-0.6,
                                   ZPulseOrigin=1.25, XPulseWidth=0.5, YPulseWidth=0.5,
                                   ZPulseWidth=0.5)
    amr = data_of(pulse)
    checks.require(amr.IsA('vtkOverlappingAMR'), f'an overlapping AMR ({amr.GetClassName()})')
    tf = [0.0, 0.0, 0.5, 0.0, 1.0, 1.0, 0.5, 0.0]   # identity: rho = Gaussian-Pulse
    # Exact: visible cells only; and what a twice-counted refined region would weigh.
    m_once, m_twice, leaf_exact, parts, all_parts = 0.0, 0.0, {}, [], []
    for key, leaf in leaves(amr):
        masses, centres, volumes = cell_masses(leaf, 'CELLS', 'Gaussian-Pulse', tf)
        all_masses = evaluate(tf, vtk_to_numpy(leaf.GetCellData().GetArray(
            'Gaussian-Pulse'))) * volumes
        sizes = np.tile(leaf.GetSpacing(), (len(masses), 1))
        m_once += masses.sum()
        m_twice += all_masses.sum()
        leaf_exact[key] = box_moments(masses, centres, sizes)
        parts.append((masses, centres, sizes))
        all_parts.append((all_masses, centres, sizes))
    exact = box_moments(*(np.concatenate([p[i] for p in parts]) for i in range(3)))
    twice = box_moments(*(np.concatenate([p[i] for p in all_parts]) for i in range(3)))
    print(f'  AMR: {amr.GetNumberOfLevels()} levels, leaves '
          f'{[(k, l.GetDimensions()) for k, l in leaves(amr)]}; exact mass {m_once:.6f}, '
          f'counted per level {m_twice:.6f}')
    # One fine image: samples at the centres of sub-boxes of h = finest spacing / 4, so
    # every sub-box lies in one visible AMR cell. The trilinear interpolant of the samples
    # integrates like the sub-boxes except in the half-layer outside the outer samples:
    # the resampling error of the mass is that layer's mass, sum f_i (h^3 - w_i), and the
    # image's variance exceeds the AMR's by h^2 / 6 - h^2 / 12 per axis (hat moments).
    finest = min(min(l.GetSpacing()) for _, l in leaves(amr))
    h = finest / 4.0
    b = [0.0] * 6
    amr.GetBounds(b)
    dims = [int(round((b[2 * a + 1] - b[2 * a]) / h)) for a in range(3)]
    bounds = sum(([b[2 * a] + h / 2, b[2 * a + 1] - h / 2] for a in range(3)), [])
    resampled = ResampleToImage(Input=pulse, UseInputBounds=0, SamplingBounds=bounds,
                                SamplingDimensions=dims)
    fine = PassArrays(Input=resampled, PointDataArrays=['Gaussian-Pulse'], CellDataArrays=[])
    image = data_of(fine)
    checks.require(image.GetPointData().GetArray('vtkGhostType') is None,
                   'the fine image has no ghost array left')
    rho = evaluate(tf, vtk_to_numpy(image.GetPointData().GetArray('Gaussian-Pulse')))
    fine_moments = trilinear_moments(image, rho)
    weights = np.einsum('i,j,k->kji', *(hat_weights(x)[0] for x in
                                        image_axes(image, cells=False)))
    layer = float((rho.reshape(weights.shape) * (h ** 3 - weights)).sum())
    tolerance = layer * (1 + 1e-6) + 1e-9 * m_once
    print(f'  fine image {image.GetDimensions()}, h = {h}: mass {fine_moments[0]:.6f}, '
          f'boundary half-layer {layer:.3e}, double counting would add '
          f'{m_twice - m_once:.4f}')
    checks.require(m_twice - m_once > 20 * tolerance,
                   'the check tells a twice-counted refined region from resampling error')

    function = CreatePiecewiseFunction(Points=tf)
    # 2.5-wide domain of 0.5 and 0.25 cells: the default steps (5 cell sizes) leave the
    # leaf most of the time (batch-means tau 30-70); shorter steps and more jumps (exact at
    # any setting) bring tau to 10-20, like the other cases.
    sampler = MetropolisPointSampler(Input=pulse, Scalars=['CELLS', 'Gaussian-Pulse'],
                                     TransferFunction=function, StepLength=2,
                                     JumpInterval=5, NumberOfPoints=n, Seed=17)
    catcher = MessageCatcher(sampler)
    expected = composite_expectations(amr, 'CELLS', 'Gaussian-Pulse', tf)
    points, index, cloud = sampled_cloud(checks, sampler, n, expected)
    checks.expect(not catcher.errors, f'sampler errors: {catcher.errors}')
    total = field_scalar(cloud, 'TotalMass')
    checks.expect(abs(total - m_once) <= 1e-9 * m_once,
                  f'TotalMass {total} != mass of the visible cells {m_once}')
    checks.expect(abs(total - fine_moments[0]) <= tolerance,
                  f'TotalMass {total} vs fine image {fine_moments[0]}: off by '
                  f'{total - fine_moments[0]:.3e}, resampling error {tolerance:.3e}')
    # Moments: the points are a stratified sample (n_l per leaf), so the exact target is
    # sum_l (n_l / n) E_l[.] from each leaf's visible cells; the fine image's moments must
    # agree too (they differ from the AMR's by the h^2 / 12 variance and the half-layer).
    c = exact[1]
    share_error = np.abs(np.array([(index == k).sum() / n - leaf_exact[k][0] / m_once
                                   for k in leaf_exact]))
    zm, mean_target, taus, sd_mean = stratified_z(
        points, index, {k: m[1] for k, m in leaf_exact.items()})
    zs, second_target, _, sd_second = stratified_z(
        second_moments(points, c), index,
        {k: upper(m[2] + np.outer(m[1] - c, m[1] - c)) for k, m in leaf_exact.items()})
    fine_second = upper(fine_moments[2] + np.outer(fine_moments[1] - c, fine_moments[1] - c))
    zm_fine = np.abs(points.mean(axis=0) - fine_moments[1]) / sd_mean
    zs_fine = np.abs(second_moments(points, c).mean(axis=0) - fine_second) / sd_second
    exact_second = upper(exact[2])
    print(f'  mean {points.mean(axis=0).round(4)}: exact {exact[1].round(4)} (with the '
          f'drawn shares {mean_target.round(4)}) z {zm.round(2)}, fine image '
          f'{fine_moments[1].round(4)} z {zm_fine.round(2)}; second moments z max '
          f'{zs.max():.2f} (fine {zs_fine.max():.2f}); resampling differences '
          f'{(np.abs(exact[1] - fine_moments[1]) / sd_mean).max():.2f} and '
          f'{(np.abs(exact_second - fine_second) / sd_second).max():.2f} sd; a twice-'
          f'counted refined region would move the mean by '
          f'{(np.abs(twice[1] - exact[1]) / sd_mean).round(1)} sd; share errors '
          f'{share_error.max():.1e}; leaf taus '
          f'{ {k: t.round(1).tolist() for k, t in taus.items()} }')
    checks.expect(zm.max() <= Z_LIMIT, f'AMR mean off the exact one: z {zm.round(2)}')
    checks.expect(zs.max() <= Z_LIMIT, f'AMR second moments off: z {zs.round(2)}')
    checks.expect(zm_fine.max() <= Z_LIMIT,
                  f'AMR mean off the fine image\'s: z {zm_fine.round(2)}')
    checks.expect(zs_fine.max() <= Z_LIMIT,
                  f'AMR second moments off the fine image\'s: z {zs_fine.round(2)}')
    # The same fine image through the sampler: its TotalMass is the numpy trilinear mass.
    reference = MetropolisPointSampler(Input=fine, Scalars=['POINTS', 'Gaussian-Pulse'],
                                       TransferFunction=function, NumberOfPoints=1000,
                                       Seed=17)
    m_fine = field_scalar(data_of(reference), 'TotalMass')
    checks.expect(abs(m_fine - fine_moments[0]) <= 1e-9 * m_fine,
                  f'the sampler\'s mass of the fine image {m_fine} != numpy {fine_moments[0]}')
    density_field(checks, sampler, amr, expected, 'CELLS', 'Gaussian-Pulse', tf)
    images(checks, sampler, n, total)


def write_time_series(times, centre, sigma, dims):
    from vtkmodules.vtkIOXML import vtkXMLImageDataWriter
    from vtkmodules.util.numpy_support import numpy_to_vtk
    entries = []
    for k, t in enumerate(times):
        im = vtkImageData()
        im.SetDimensions(dims)
        im.SetSpacing([1.0 / (d - 1) for d in dims])
        z, y, x = np.meshgrid(*[np.linspace(0, 1, dims[a]) for a in (2, 1, 0)],
                              indexing='ij')
        c = centre(t)
        blob = np.exp(-((x - c[0]) ** 2 + (y - c[1]) ** 2 + (z - c[2]) ** 2) /
                      (2 * sigma ** 2))
        a = numpy_to_vtk(blob.ravel(), deep=1)
        a.SetName('Blob')
        im.GetPointData().AddArray(a)
        name = f'blob_{k}.vti'
        w = vtkXMLImageDataWriter()
        w.SetFileName(os.path.join(SCRATCH, name))
        w.SetInputData(im)
        w.SetDataModeToBinary()
        w.Write()
        entries.append(f'    <DataSet timestep="{t!r}" part="0" file="{name}"/>')
    pvd = os.path.join(SCRATCH, 'blob.pvd')
    with open(pvd, 'w') as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n'
                '  <Collection>\n' + '\n'.join(entries) + '\n  </Collection>\n</VTKFile>\n')
    return pvd


def case_time(checks):
    times = [0.0, 1.0, 2.5, 4.0]
    sigma, dims, n = 0.08, [33, 33, 33], 40000

    def centre(t):
        return np.array([0.3 + 0.1 * t, 0.5 - 0.02 * t, 0.4 + 0.05 * t])

    reader = OpenDataFile(write_time_series(times, centre, sigma, dims))
    checks.require(list(reader.TimestepValues) == times,
                   f'reader time steps {list(reader.TimestepValues)} != {times}')
    tf = [0.0, 0.0, 0.5, 0.0, 1.0, 1.0, 0.5, 0.0]
    sampler = MetropolisPointSampler(Input=reader, Scalars=['POINTS', 'Blob'],
                                     TransferFunction=CreatePiecewiseFunction(Points=tf),
                                     NumberOfPoints=n, Seed=19)
    xray = ParticleImageAccumulator(Input=OutputPort(sampler, 0),
                                    Source=OutputPort(sampler, 1), RenderingModel='XRay')
    others = [ParticleImageAccumulator(Input=OutputPort(sampler, 0),
                                       Source=OutputPort(sampler, 1), RenderingModel=m)
              for m in MODELS[1:]]
    sampler.UpdatePipeline(times[0])
    steps = time_steps(sampler)
    checks.expect(np.allclose(steps, times) and len(steps) == len(times),
                  f'the sampler\'s TIME_STEPS {steps} != the reader\'s {times}')
    info = sampler.GetDataInformation().DataInformation
    checks.expect(info.GetNumberOfTimeSteps() == len(times) and
                  tuple(info.GetTimeRange()) == (times[0], times[-1]),
                  f'the sampler\'s data information: {info.GetNumberOfTimeSteps()} time steps, '
                  f'range {info.GetTimeRange()}')
    xray.UpdatePipeline(times[0])
    checks.expect(np.allclose(time_steps(xray), times),
                  f'the accumulator\'s TIME_STEPS {time_steps(xray)}')
    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    keeper = GetTimeKeeper()
    checks.expect(np.allclose(list(keeper.TimestepValues), times),
                  f'time keeper steps {list(keeper.TimestepValues)}')
    means = []
    for t in times[::-1] + times[:1]:   # backwards, then back to the first
        scene.AnimationTime = t
        data = data_of(reader, time=t)
        rho = evaluate(tf, point_array(data, 'Blob'))
        mass, mu, _ = trilinear_moments(data, rho)
        checks.expect(np.linalg.norm(mu - centre(t)) < 0.05 / (dims[0] - 1),
                      f't = {t}: the data\'s mean {mu} is not the blob centre {centre(t)}')
        cloud = data_of(sampler, time=t)
        stamp = cloud.GetInformation().Get(vtkDataObject.DATA_TIME_STEP()) \
            if cloud.GetInformation().Has(vtkDataObject.DATA_TIME_STEP()) else None
        checks.expect(stamp == t, f't = {t}: the cloud is stamped {stamp}')
        pts = vtk_to_numpy(cloud.GetPoints().GetData()).astype(np.float64)
        checks.expect(len(pts) == n, f't = {t}: {len(pts)} points')
        total = field_scalar(cloud, 'TotalMass')
        checks.expect(abs(total - mass) <= 1e-9 * mass,
                      f't = {t}: TotalMass {total} != exact {mass}')
        z, _, taus, _ = stratified_z(pts, np.zeros(len(pts), int), {0: mu})
        means.append(pts.mean(axis=0))
        print(f'  t = {t}: mean {pts.mean(axis=0).round(4)}, blob mean {mu.round(4)}, '
              f'z {z.round(2)} (tau {taus[0].round(2)})')
        checks.expect(z.max() <= Z_LIMIT, f't = {t}: mean {pts.mean(axis=0)} vs the blob\'s '
                      f'{mu}: z {z.round(2)}')
        img = data_of(xray, time=t)
        count = point_array(img, 'Count')
        u, v = pixel_centres(dict(dims=img.GetDimensions(), origin=img.GetOrigin(),
                                  spacing=img.GetSpacing()))
        cu = float((count * u.ravel()).sum() / count.sum())
        cv = float((count * v.ravel()).sum() / count.sum())
        du, dv = img.GetSpacing()[:2]
        # binning moves each point by at most half a pixel
        checks.expect(abs(cu - pts[:, 0].mean()) <= du / 2 and
                      abs(cv - pts[:, 1].mean()) <= dv / 2,
                      f't = {t}: X-ray centroid ({cu:.4f}, {cv:.4f}) is not the points\' '
                      f'({pts[:, 0].mean():.4f}, {pts[:, 1].mean():.4f})')
        for acc in others:
            est = point_array(data_of(acc, time=t), 'Estimate')
            checks.expect(est is not None and np.all(np.isfinite(est)) and est.max() > 0,
                          f't = {t}: {acc.RenderingModel} image')
    checks.expect(np.array_equal(means[-1], means[-2]),
                  'the first time again gives the same points (same seed)')
    for proxy in others + [xray, sampler]:
        Delete(proxy)


CASES = [('multiblock of disjoint blocks', case_multiblock),
         ('nested blocks, empty leaf, leaf without the array', case_nested),
         ('partitioned data set collection', case_collection),
         ('Exodus II file', case_exodus),
         ('overlapping AMR', case_amr),
         ('time series (.pvd of .vti)', case_time)]


def main():
    failed = []
    selected = sys.argv[2:]
    for name, case in CASES:
        if selected and not any(s in case.__name__ for s in selected):
            continue
        checks = Checks(name)
        start = time.time()
        print(f'[{name}]')
        try:
            case(checks)
        except CaseFailure:
            pass
        except Exception:   # noqa: BLE001: report every case
            checks.failures.append('exception:\n' + traceback.format_exc())
            print(f'  FAIL [{name}] exception:\n{traceback.format_exc()}')
        print(f'  {"FAILED" if checks.failures else "passed"} in {time.time() - start:.1f} s')
        if checks.failures:
            failed.append(checks)
    shutil.rmtree(SCRATCH, ignore_errors=True)
    if failed:
        print('\nFAILED cases:')
        for checks in failed:
            print(f'- {checks.name}: {len(checks.failures)} failed check(s)')
            for message in checks.failures:
                print(f'    {message.splitlines()[0] if message else message}')
        sys.exit(1)
    print('pvpython composite test passed')


if __name__ == 'metropolis_composite_cases':
    main()
