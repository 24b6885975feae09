// The normals pass of vtkMetropolisPointSampler (GenerateNormals): after a run, the gradient
// of the sampled scalar at every point, from the interpolant of the cell the point lies in,
// as the point arrays Normals and GradientMagnitude. It reads the run's points and each
// leaf's set-up (its scalars, its cell search) and changes neither.
#ifndef MetropolisSamplerNormals_h
#define MetropolisSamplerNormals_h

namespace metropolis
{
namespace sampler
{

struct RunResult;
struct SamplerExecution;

/// Normals and GradientMagnitude for every point of the run (each leaf's points from its
/// own leaf): image data in closed form by index arithmetic, tetrahedra from their
/// barycentric maps, other cells through the set-up's cell locator and VTK's shape-function
/// derivatives. Threaded; bit-identical for any number of threads.
void WriteNormals(const SamplerExecution& e, RunResult& run);

} // namespace sampler
} // namespace metropolis

#endif
