#include "nn/blas.h"

#include <cblas.h>

#include <mutex>
#include <vector>

extern "C" {
void openblas_set_num_threads(int);
int openblas_get_num_threads(void);
char* openblas_get_config(void);
}

namespace prec::nn {

namespace {
// Big enough that OpenBLAS splits it over both threads (its threshold is far below 512^3).
constexpr int kWarmSize = 512;
constexpr int kWarmThreads = 2;

void runWarmSgemm() {
  const int previous = openblas_get_num_threads();
  std::vector<float> a(std::size_t(kWarmSize) * kWarmSize, 1.0f), c(a.size());
  openblas_set_num_threads(kWarmThreads);
  cblas_sgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, kWarmSize, kWarmSize, kWarmSize, 1.0f,
              a.data(), kWarmSize, a.data(), kWarmSize, 0.0f, c.data(), kWarmSize);
  openblas_set_num_threads(previous);
}
}  // namespace

void warmBlas() {
  static std::once_flag once;
  std::call_once(once, runWarmSgemm);
}

int setBlasThreads(int threads) {
  warmBlas();
  const int previous = openblas_get_num_threads();
  openblas_set_num_threads(threads < 1 ? 1 : threads);
  return previous;
}

int blasThreads() {
  return openblas_get_num_threads();
}

const char* blasConfig() {
  return openblas_get_config();
}

}  // namespace prec::nn
