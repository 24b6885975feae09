// Whether the core's AVX-512 kernels run: the processor has AVX-512 F and DQ, and the
// environment variable METROPOLIS_NO_AVX512 is unset or 0. Chosen once, at the first call
// (not at static initialisation, which another library's initialisers may precede). Every
// kernel gives the same numbers as its plain path, bit for bit; the variable lets the tests
// and benchmarks run the plain paths on the same machine.
#ifndef Avx512_h
#define Avx512_h

namespace metropolis
{
bool UseAvx512();
} // namespace metropolis

#endif
