// PrefetchLine: start loading the cache line of an address into the caches, in a way the
// optimizer keeps. GCC 12 at -O2 drops __builtin_prefetch where the address is computed
// through a reference held in a struct, or where the prefetch is the only statement under
// a condition (its dead-code elimination counts the builtin as removable): the draws'
// prefetches had vanished from the compiled library. On x86-64 an asm statement is never
// removed; elsewhere the builtin.
#ifndef MetropolisPrefetchLine_h
#define MetropolisPrefetchLine_h

namespace metropolis
{

inline void PrefetchLine(const void* p)
{
#if defined(__GNUC__) && defined(__x86_64__)
  asm volatile("prefetcht0 %0" : : "m"(*static_cast<const char*>(p)));
#else
  __builtin_prefetch(p);
#endif
}

} // namespace metropolis

#endif
