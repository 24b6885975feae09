// The preview of vtkMetropolisPointSampler (PreviewPoints): on an execution that would
// build a set-up for a large image volume, a few exact independent draws from rho without
// one (Core/BlockSampler.h), so that the first picture comes within about a second; the
// next execution (RefinePreview) runs in full.
#ifndef MetropolisSamplerPreview_h
#define MetropolisSamplerPreview_h

#include <vtkType.h>

#include <string>

namespace metropolis
{
namespace sampler
{

struct SamplerExecution;

/// Why this execution cannot preview ("": it can): it must sample one axis-aligned image
/// (no composite, no MPI pieces, no streamed passes, no ghost cells) of at least
/// minimumVertices vertices, from a one-component point array of float, double, 8- or
/// 16-bit integers in the standard layout, pre-classified, without normals.
std::string PreviewRefusal(const SamplerExecution& e, vtkIdType minimumVertices);

/// The preview of min(points, NumberOfPoints) points into the execution's outputs: port 0
/// the points (as the full run writes them) with field data Preview = 1, SamplingMethod
/// "Preview", TotalMass estimated from the acceptance and TotalMassStandardError; port 1
/// the input's structure and arrays without Density (computed by the full run only), with
/// the same TotalMass and Preview. False when it drew nothing (rho vanishes, or aborted):
/// the caller then runs in full.
bool RunPreview(SamplerExecution& e, vtkIdType points);

} // namespace sampler
} // namespace metropolis

#endif
