#pragma once
// GCC 12 reports a false -Wmaybe-uninitialized inside its own avx512fintrin.h whenever
// Eigen's AVX-512 double-precision reductions are inlined (GCC bug 105593, fixed in GCC 13).
// Include it before any Eigen header (nn/types.h and eval/clustering_metrics.h do).
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
