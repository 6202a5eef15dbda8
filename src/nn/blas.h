#pragma once
// The BLAS behind Eigen's products (EIGEN_USE_BLAS, OpenBLAS). Eigen itself runs
// single-threaded (no OpenMP), so OpenBLAS's pool is the only one: no two pools fighting.
namespace prec::nn {

// Sets OpenBLAS's thread count (1 or 2 on this machine); returns the previous count.
// Warms the library first (warmBlas).
int setBlasThreads(int threads);
int blasThreads();
// setBlasThreads for a scope: the previous count comes back at its end.
class ScopedBlasThreads {
 public:
  explicit ScopedBlasThreads(int threads) : previous_(setBlasThreads(threads)) {}
  ~ScopedBlasThreads() { setBlasThreads(previous_); }
  ScopedBlasThreads(const ScopedBlasThreads&) = delete;
  ScopedBlasThreads& operator=(const ScopedBlasThreads&) = delete;

 private:
  int previous_;
};
// The BLAS library's self-description, e.g. "OpenBLAS 0.3.21 ... Haswell MAX_THREADS=64".
const char* blasConfig();

// Once per process: one 512^3 sgemm on 2 threads, then the caller's thread count again.
// Debian's OpenBLAS 0.3.21 on AVX2 hosts runs single-thread sgemm 2-3.5x slower in a process
// that has never run a multi-threaded sgemm (OPENBLAS_NUM_THREADS=1 does not avoid it).
// setBlasThreads, gemm and the Mlp constructor call it, so programs need not; later calls
// return at once. Costs a few milliseconds.
void warmBlas();

}  // namespace prec::nn
