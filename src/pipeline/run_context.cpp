#include "pipeline/run_context.h"

#include "util/error.h"

namespace prec::pipeline {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void checkCancel(const std::atomic<bool>* cancel, const std::string& where) {
  if (cancel && cancel->load()) throw Cancelled(msg("training cancelled during ", where));
}

}  // namespace prec::pipeline
