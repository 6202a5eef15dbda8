#pragma once
// The BLAS behind Eigen's products (EIGEN_USE_BLAS, OpenBLAS). Eigen itself runs
// single-threaded (no OpenMP), so OpenBLAS's pool is the only one: no two pools fighting.
namespace prec::nn {

// Sets OpenBLAS's thread count (1 or 2 on this machine); returns the previous count.
int setBlasThreads(int threads);
int blasThreads();
// The BLAS library's self-description, e.g. "OpenBLAS 0.3.21 ... Haswell MAX_THREADS=64".
const char* blasConfig();

}  // namespace prec::nn
