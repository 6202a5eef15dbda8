#pragma once
// The 1-minute load average (/proc/loadavg), for benchmarks that print the load beside their
// figures; -1 where it cannot be read.
#include <cstdio>

namespace prec {

inline double loadAverage1() {
  double l = -1;
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &l) != 1) l = -1;
    std::fclose(f);
  }
  return l;
}

}  // namespace prec
