#include "nn/blas.h"

extern "C" {
void openblas_set_num_threads(int);
int openblas_get_num_threads(void);
char* openblas_get_config(void);
}

namespace prec::nn {

int setBlasThreads(int threads) {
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
