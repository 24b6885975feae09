// The number of threads a parallel loop of the core uses: the caller's request, or all
// that OpenMP offers when the request is 0. Every OpenMP loop of the core and of the
// filters passes its count through here, so NumberOfThreads = 1 runs on one thread.
#ifndef MetropolisThreads_h
#define MetropolisThreads_h

#ifdef _OPENMP
#include <omp.h>
#endif

namespace metropolis
{

inline int ResolveThreads(int requested)
{
#ifdef _OPENMP
  return requested > 0 ? requested : omp_get_max_threads();
#else
  (void)requested;
  return 1;
#endif
}

} // namespace metropolis

#endif
