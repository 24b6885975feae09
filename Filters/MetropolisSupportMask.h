// The support of a source's density for z_max (MetropolisSupportDepth): the cells where
// rho > 0 somewhere, from its cell array "Density", or from its point array "Density" (a
// cell with a positive corner), without the cells that carry no density (ghosts owned by
// another piece, blanked cells, cells a finer AMR level covers).
#ifndef MetropolisSupportMask_h
#define MetropolisSupportMask_h

#include "Core/LargeAllocation.h"

#include <string>
#include <vector>

class vtkDataSet;

namespace metropolis
{

/// One flag a cell (or point): huge pages, and not zeroed when allocated by size (every
/// flag is then written; a gigabyte of flags at 1024^3 is not written twice).
using CellFlags = std::vector<unsigned char, LargeAllocator<unsigned char>>;

/// Per-cell (or per-point) flags, or why there are none.
struct SupportFlags
{
  CellFlags Values;
  std::string Error;
  bool Ok = true;
};

/// mask[c] = 1 where rho > 0 somewhere in cell c: its cell Density, or one of its corners'
/// point Density (rho >= 0 interpolates to 0 only if every corner is 0), ghosts left out.
SupportFlags SupportMask(vtkDataSet* source, int threads);

} // namespace metropolis

#endif
