#pragma once
// GCC 12 reports a false -Wmaybe-uninitialized inside its own avx512fintrin.h whenever
// Eigen's AVX-512 double-precision reductions are inlined (GCC bug 105593, fixed in GCC 13).
// nn/types.h includes it, so it covers every file built on nn (the tests run in double).
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
