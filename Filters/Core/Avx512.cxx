#include "Avx512.h"

#include <cstdlib>
#include <string>

namespace metropolis
{
namespace
{
bool ChooseAvx512()
{
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  const char* off = std::getenv("METROPOLIS_NO_AVX512");
  __builtin_cpu_init();
  return !(off && *off && std::string(off) != "0") && __builtin_cpu_supports("avx512f") &&
         __builtin_cpu_supports("avx512dq");
#else
  return false;
#endif
}
} // namespace

bool UseAvx512()
{
  static const bool chosen = ChooseAvx512();
  return chosen;
}
} // namespace metropolis
