#include "MetropolisSamplerScalars.h"

#include "Core/BlockSampler.h"
#include "MetropolisComputedDensity.h"
#include "MetropolisLargeArrays.h"
#include "MetropolisPipelineHelpers.h"
#include "MetropolisSamplerBlocks.h"
#include "MetropolisSamplerExecution.h"
#include "MetropolisSamplerPoints.h"

#include <vtkAlgorithm.h>
#include <vtkArrayDispatch.h>
#include <vtkDataArrayRange.h>
#include <vtkDataSet.h>
#include <vtkDataSetAttributes.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkUnsignedCharArray.h>

#include <cmath>
#include <limits>
#include <type_traits>

namespace metropolis
{
namespace sampler
{
namespace
{

// The chosen component of any array (or its magnitude) as doubles.
struct ExtractScalars
{
  /// The chosen component (or the magnitude) of every tuple as a double, written to
  /// out[stride * i] (stride 2: straight into the (rho, scalar) pairs of a pre-classified
  /// field); in the same pass, the finite values' range and the non-finite count.
  struct Range
  {
    double Low = std::numeric_limits<double>::infinity();
    double High = -std::numeric_limits<double>::infinity();
    std::int64_t NonFinite = 0;
  };

  /// Where the values go: out[stride * i] (null: the range only).
  template<typename Out>
  struct Target
  {
    int Component;
    int Threads;
    Out* Values;
    int Stride;
  };

  template<typename ArrayT, typename Out>
  void operator()(ArrayT* array, const Target<Out>& target, Range& range) const
  {
    const int component = target.Component;
    const int threads = target.Threads;
    Out* out = target.Values;
    const int stride = target.Stride;
    const auto tuples = vtk::DataArrayTupleRange(array);
    const vtkIdType n = tuples.size();
    const int width = tuples.GetTupleSize();
    double lo = range.Low, hi = range.High;
    std::int64_t bad = 0;
#pragma omp parallel for schedule(static) num_threads(threads) reduction(min : lo) \
  reduction(max : hi) reduction(+ : bad)
    for (vtkIdType i = 0; i < n; ++i)
    {
      const auto tuple = tuples[i];
      double value;
      if (component >= 0)
      {
        value = static_cast<double>(tuple[component]);
      }
      else if (width == 1)
      {
        value = static_cast<double>(tuple[0]);
      }
      else
      {
        double sum = 0.0;
        for (int c = 0; c < width; ++c)
        {
          const double v = static_cast<double>(tuple[c]);
          sum += v * v;
        }
        value = std::sqrt(sum);
      }
      if (out) // null: the range only
      {
        out[static_cast<std::size_t>(stride) * static_cast<std::size_t>(i)] =
          static_cast<Out>(value);
      }
      if (std::isfinite(value))
      {
        lo = std::min(lo, value);
        hi = std::max(hi, value);
      }
      else
      {
        ++bad;
      }
    }
    range.Low = lo;
    range.High = hi;
    range.NonFinite += bad;
  }
};

/// Whether an array's scalars are all exactly floats: one component of a float or a
/// 8- or 16-bit integer array (a magnitude is computed in double, and is not).
bool CompactScalars(vtkDataArray* array, int component)
{
  if (component < 0 && array->GetNumberOfComponents() > 1)
  {
    return false;
  }
  switch (array->GetDataType())
  {
    case VTK_FLOAT:
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
    case VTK_UNSIGNED_CHAR:
    case VTK_SHORT:
    case VTK_UNSIGNED_SHORT:
      return true;
    default:
      return false;
  }
}

/// The in-place type of an array CompactScalars accepts.
metropolis::DensityField::InPlaceType InPlaceTypeOf(int vtkType)
{
  using T = metropolis::DensityField::InPlaceType;
  switch (vtkType)
  {
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
      return T::Int8;
    case VTK_UNSIGNED_CHAR:
      return T::UInt8;
    case VTK_SHORT:
      return T::Int16;
    case VTK_UNSIGNED_SHORT:
      return T::UInt16;
    default:
      return T::Float;
  }
}

/// Whether a field is pre-classified: the transfer function at the vertices (the paper's
/// order), or cell data (one value a cell either way). FinishDensityField sets the mode.
bool PreClassified(const SetUpOptions& options, const metropolis::DensityField& field)
{
  return !(options.PostClassified && !field.CellCentred);
}

/// The scalars of one array into the target (its range only when it has no values).
template<typename Out>
void Extract(vtkDataArray* array,
  const ExtractScalars::Target<Out>& target,
  ExtractScalars::Range& range)
{
  if (!vtkArrayDispatch::Dispatch::Execute(array, ExtractScalars{}, target, range))
  {
    ExtractScalars{}(array, target, range);
  }
}

/// The range a leaf's scalars span and how many are not finite.
struct LeafRange
{
  double Low = std::numeric_limits<double>::infinity();
  double High = -std::numeric_limits<double>::infinity();
  std::int64_t NonFinite = 0;
};

LeafRange CopyLeafScalars(const SamplerExecution& e,
  const Leaf& leaf,
  metropolis::DensityField& field,
  ExtractScalars::Range range);

/// A leaf's scalars (the chosen component or the magnitude, as doubles). A field that will
/// be pre-classified gets them straight in the odd slots of its (rho, scalar) pairs; a
/// float or 8/16-bit array that is all finite is read in place (FinishDensityField).
LeafRange ExtractLeafScalars(const SamplerExecution& e,
  const Leaf& leaf,
  metropolis::DensityField& field)
{
  field.CellCentred = leaf.Association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
  vtkDataArray* array = leaf.Array;
  const SetUpOptions& options = e.Options.SetUp;
  const int component = array->GetNumberOfComponents() == 1 ? 0 : options.ScalarComponent;
  const int threads = e.Options.Run.Threads;
  const bool pairs = PreClassified(options, field);
  ExtractScalars::Range range;
  if (pairs && array->GetNumberOfComponents() == 1 && array->HasStandardMemoryLayout() &&
      CompactScalars(array, component))
  {
    if (options.HasTransferFunction)
    {
      // The range is not needed (no default ramp): the pre-classification checks the
      // scalars and finds it in its own pass (CheckFinite), and copies them if it must.
      field.ScalarInPlace = array->GetVoidPointer(0);
      field.InPlaceKind = InPlaceTypeOf(array->GetDataType());
      field.CheckFinite = true;
      return { range.Low, range.High, 0 };
    }
    Extract(array, ExtractScalars::Target<float>{ component, threads, nullptr, 1 }, range);
    if (range.NonFinite == 0)
    {
      field.ScalarInPlace = array->GetVoidPointer(0);
      field.InPlaceKind = InPlaceTypeOf(array->GetDataType());
      return { range.Low, range.High, 0 };
    }
  }
  range.NonFinite = 0; // counted again by the copy below (the range pass may have counted)
  return CopyLeafScalars(e, leaf, field, range);
}

/// A leaf's scalars copied (ExtractLeafScalars when they are not read in place): floats
/// pairs for scalars that are exactly floats, else doubles, with their range.
LeafRange CopyLeafScalars(const SamplerExecution& e,
  const Leaf& leaf,
  metropolis::DensityField& field,
  ExtractScalars::Range range)
{
  vtkDataArray* array = leaf.Array;
  const SetUpOptions& options = e.Options.SetUp;
  const int component = array->GetNumberOfComponents() == 1 ? 0 : options.ScalarComponent;
  const int threads = e.Options.Run.Threads;
  const bool pairs = PreClassified(options, field);
  const std::size_t n = static_cast<std::size_t>(array->GetNumberOfTuples());
  if (pairs && CompactScalars(array, component))
  {
    field.Compact.resize(2 * n); // (rho, scalar) as floats: PreClassifyCompact
    Extract(array,
      ExtractScalars::Target<float>{ component, threads, field.Compact.data() + 1, 2 },
      range);
  }
  else
  {
    metropolis::LargeVector<double>& out = pairs ? field.Interleaved : field.Scalar;
    out.resize(pairs ? 2 * n : n);
    Extract(array,
      ExtractScalars::Target<double>{
        component, threads, out.data() + (pairs ? 1 : 0), pairs ? 2 : 1 },
      range);
  }
  return { range.Low, range.High, range.NonFinite };
}

/// rho of a pre-classified field not read in place, as port 1's Density: floats for the
/// compact layout (its own rho), doubles for the double pairs (rho may be 1e-300).
vtkSmartPointer<vtkDataArray> CopyDensity(const metropolis::DensityField& field,
  vtkIdType n,
  int threads)
{
  auto fill = [&](auto array) -> vtkSmartPointer<vtkDataArray>
  {
    metropolis::AllocateLargeTuples(array.GetPointer(), n);
    auto* values = array->GetPointer(0);
    using Value = std::remove_pointer_t<decltype(values)>;
#pragma omp parallel for schedule(static) num_threads(threads)
    for (vtkIdType i = 0; i < n; ++i)
    {
      values[i] = static_cast<Value>(field.DensityAt(i));
    }
    return array;
  };
  vtkSmartPointer<vtkDataArray> out = !field.Compact.empty()
                                        ? fill(vtkSmartPointer<vtkFloatArray>::New())
                                        : fill(vtkSmartPointer<vtkDoubleArray>::New());
  out->SetName("Density");
  return out;
}

/// The cells that carry no density: REFINEDCELL (covered by a finer AMR level, which
/// carries that region's density, vtkAMRUtilities::BlankCells), HIDDENCELL (blanked) and
/// DUPLICATECELL (a ghost owned by another piece).
void ExcludeCells(vtkDataSet* data, metropolis::DensityField& field)
{
  vtkUnsignedCharArray* ghosts = data->GetCellGhostArray();
  if (!ghosts)
  {
    return;
  }
  const vtkIdType cells = data->GetNumberOfCells();
  const unsigned char excluded = vtkDataSetAttributes::DUPLICATECELL |
                                 vtkDataSetAttributes::HIDDENCELL |
                                 vtkDataSetAttributes::REFINEDCELL;
  field.Excluded.assign(static_cast<std::size_t>(cells), 0);
  for (vtkIdType c = 0; c < cells && c < ghosts->GetNumberOfTuples(); ++c)
  {
    field.Excluded[static_cast<std::size_t>(c)] = (ghosts->GetValue(c) & excluded) ? 1 : 0;
  }
}

/// Port 1's n floats for the stored split layout: the replaced set-up's (`old`), written
/// again when nobody else holds them (a representation or filter showing port 1 does),
/// else new ones.
vtkSmartPointer<vtkFloatArray> PortFloats(vtkIdType n, vtkDataArray* old, KeptPointArrays* counts)
{
  auto* floats = vtkFloatArray::SafeDownCast(old);
  if (floats && floats->GetReferenceCount() == 1 && floats->GetNumberOfComponents() == 1 &&
      floats->GetNumberOfTuples() == n)
  {
    floats->Modified();
    if (counts)
    {
      ++counts->Reused;
    }
    return floats;
  }
  auto rho = vtkSmartPointer<vtkFloatArray>::New();
  metropolis::AllocateLargeTuples(rho.GetPointer(), n);
  return rho;
}

/// rho at the vertices or cells, (rho, scalar) side by side: a chain step reads half the
/// cache lines. The scalars are already in place (ExtractLeafScalars).
vtkSmartPointer<vtkDataArray> PreClassify(metropolis::DensityField& field,
  vtkIdType n,
  int threads,
  vtkSmartPointer<vtkDataArray>* recycled,
  KeptPointArrays* counts,
  vtkDataArray* computedFrom = nullptr,
  const metropolis::DensityField::ClassifiedPass* checked = nullptr)
{
  if (field.ScalarInPlace && field.RhoFloat.empty())
  {
    // The array in place (ExtractLeafScalars found it finite): rho as floats only, or
    // exact double pairs when rho leaves a float's range. The floats are port 1's
    // Density array itself: stored once. The replaced set-up's floats are written again
    // when nobody else holds them (a representation or filter showing port 1 does). With
    // computedFrom (a volume that draws by blocks) no float is stored: port 1's Density
    // computes rho from those scalars when read (the Computed layout), and the same pass
    // only checks the scalars and finds rho's range (or `checked` has found them: the
    // caller's pass that built the blocks).
    const vtkSmartPointer<vtkFloatArray> rho =
      computedFrom ? nullptr : PortFloats(n, recycled ? recycled->GetPointer() : nullptr, counts);
    if (recycled)
    {
      *recycled = nullptr;
    }
    if (!field.PreClassifyScalarsInPlace(
          n, threads, rho ? rho->GetPointer(0) : nullptr, computedFrom != nullptr, checked))
    {
      return nullptr; // non-finite scalars: the caller copies them (FinishDensityField)
    }
    vtkSmartPointer<vtkDataArray> port;
    if (field.RhoComputed)
    {
      auto computed = vtkSmartPointer<ComputedDensityArray>::New();
      computed->Bind(computedFrom, field.InPlaceKind, field.Function);
      port = computed;
    }
    else if (field.RhoExternal)
    {
      port = rho;
    }
    if (port)
    {
      port->SetName("Density");
      // Its range, found while it was written (or checked), in the array's own range
      // cache: ParaView's data information asks for it (a pass over every vertex
      // otherwise: seconds at 1024^3).
      const double range[2] = { field.RhoRange[0], field.RhoRange[1] }; // finite
      metropolis::SetCachedRanges(port, range, range);
      return port;
    }
  }
  else if (!field.Compact.empty())
  {
    field.PreClassifyCompact(threads); // else it falls back to double pairs by itself
  }
  else
  {
    field.PreClassifyInterleaved(threads);
  }
  return CopyDensity(field, n, threads);
}

} // namespace

ScalarFields ExtractAllScalars(const SamplerExecution& e)
{
  ScalarFields scalars;
  scalars.Fields.assign(e.Leaves.size(), metropolis::DensityField());
  scalars.Ranges.resize(e.Leaves.size());
  std::int64_t nonFinite = 0;
  scalars.Low = std::numeric_limits<double>::infinity();
  scalars.High = -scalars.Low;
  for (std::size_t i = 0; i < e.Leaves.size(); ++i)
  {
    const LeafRange range = ExtractLeafScalars(e, e.Leaves[i], scalars.Fields[i]);
    nonFinite += range.NonFinite;
    scalars.Ranges[i] = { range.Low, range.High };
    scalars.Low = std::min(scalars.Low, range.Low);
    scalars.High = std::max(scalars.High, range.High);
  }
  if (nonFinite > 0)
  {
    vtkWarningWithObjectMacro(
      e.Filter, << nonFinite << " non-finite scalar values: the density is 0 there.");
  }
  return scalars;
}

namespace
{
/// A leaf that will draw by blocks with rho computed from its scalars in place: its blocks
/// now, in the pass that also checks the scalars and finds rho's range (`checked`), so that
/// the transfer function is evaluated once a vertex (twice before stop 42: a check pass,
/// then the blocks' pass on the first draws). Nothing where the scalars are not in place.
ComputedLeafBlocks BlocksFirst(const SamplerExecution& e,
  const Leaf& leaf,
  const metropolis::DensityField& field,
  metropolis::DensityField::ClassifiedPass& checked)
{
  ComputedLeafBlocks built;
  if (field.ScalarInPlace && field.RhoFloat.empty())
  {
    built.Blocks = ComputedBlocks(field,
      BlockGridOf(AxisAlignedImage(leaf.Data)),
      e.Options.Run.Threads,
      built.Support,
      &checked);
  }
  return built;
}
} // namespace

vtkSmartPointer<vtkDataArray> FinishDensityField(const SamplerExecution& e,
  const Leaf& leaf,
  metropolis::DensityField& field,
  double lo,
  double hi,
  vtkSmartPointer<vtkDataArray>* recycled,
  ComputedLeafBlocks* blocks)
{
  const SetUpOptions& options = e.Options.SetUp;
  field.Function = options.Function(lo, hi);
  field.Mode = PreClassified(options, field) ? metropolis::Classification::Pre
                                             : metropolis::Classification::Post;
  ExcludeCells(leaf.Data, field);
  if (field.Mode == metropolis::Classification::Pre)
  {
    const vtkIdType n = leaf.Array->GetNumberOfTuples();
    // A volume that will draw by blocks (at least BlockDrawMinimumVertices vertices): rho
    // is computed where read, not stored (0 bytes a vertex instead of 4). The chains and
    // the draws by mass, which read rho many times a point, keep it stored.
    const bool computed =
      !field.CellCentred && field.Excluded.empty() && BlockRefusalOf(e, leaf.Data).empty();
    metropolis::DensityField::ClassifiedPass checked;
    ComputedLeafBlocks built =
      computed && blocks ? BlocksFirst(e, leaf, field, checked) : ComputedLeafBlocks();
    vtkSmartPointer<vtkDataArray> density = PreClassify(field,
      n,
      e.Options.Run.Threads,
      recycled,
      e.Arrays,
      computed ? leaf.Array : nullptr,
      built.Blocks ? &checked : nullptr);
    if (field.RhoComputed && built.Blocks)
    {
      *blocks = std::move(built); // else rho left a float's range, or a scalar is not finite
    }
    if (field.NonFiniteInPlace > 0)
    {
      // The scalars read in place were not all finite (CheckFinite): copied as they would
      // have been had a range pass found it first, with the same warning.
      const LeafRange range = CopyLeafScalars(e, leaf, field, ExtractScalars::Range());
      field.ScalarRange[0] = range.Low;
      field.ScalarRange[1] = range.High;
      vtkWarningWithObjectMacro(
        e.Filter, << range.NonFinite << " non-finite scalar values: the density is 0 there.");
      field.NonFiniteInPlace = 0;
      density = PreClassify(field, n, e.Options.Run.Threads, nullptr, e.Arrays);
    }
    return density;
  }
  for (double& v : field.Scalar)
  {
    // Non-finite scalars must not poison interpolation.
    v = std::isfinite(v) ? v : 0.0;
  }
  return nullptr;
}

} // namespace sampler
} // namespace metropolis
