#pragma once
// The descriptor-spread check (docs/users.md): over a pool's segments each component needs
// std >= 0.15 and a 5th-95th percentile range >= 0.5, and every pairwise |corr| <= 0.8.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "data/pool.h"
#include "users/descriptors.h"

namespace prec::users {

struct SpreadThresholds {
  double min_std = 0.15;
  double min_range = 0.5;  // 95th minus 5th percentile
  double max_abs_corr = 0.8;
};

struct SpreadStats {
  std::array<std::string, 3> names;
  Eigen::Vector3d mean, std, p05, p95;
  Eigen::Matrix3d corr;  // Pearson
  int segments = 0;
  bool pass = false;
  std::vector<std::string> failures;  // one line per failed rule, naming component and value
};

// phi of every segment of the pool (uniform step weights): segments x 3.
Eigen::MatrixXd describePool(const data::Pool& pool, const DescriptorConfig& p);
// Percentile with linear interpolation between order statistics (numpy's default).
double percentile(std::vector<double> values, double q);
SpreadStats spreadOf(const Eigen::MatrixXd& phi, const std::array<std::string, 3>& names,
                     const SpreadThresholds& t = {});
SpreadStats describeSpread(const data::Pool& pool, const DescriptorConfig& p,
                           const SpreadThresholds& t = {});
// A readable table of the stats and the verdict.
std::string formatSpread(const SpreadStats& s);

// Squash constants fitted to a pool: with g = log(eps + raw), center = (p05(g) + p95(g)) / 2
// and scale = (p95(g) - p05(g)) / (2 ln 9), so those percentiles map to 0.9 and 0.1. For
// halfcheetah and ant the target speed is first set to the given quantile of segment mean forward
// speed.
DescriptorConfig calibrate(const data::Pool& pool, DescriptorConfig p, double speed_quantile);
// Two halves of the pool's segments, for calibrating on one and checking the spread on the
// other. The split is by whole episodes, in a seeded random order: the segments of one episode
// are alike, so an episode on both sides would let the check see what the fit saw. `fit` takes
// episodes until it holds at least half of the segments; `check` holds the rest.
struct SegmentHalves {
  data::Pool fit, check;
};
SegmentHalves splitSegmentsByEpisode(const data::Pool& pool, std::uint64_t seed);
// The YAML text of one env's entry, for config/descriptors.yaml.
std::string formatCalibration(const DescriptorConfig& p);

}  // namespace prec::users
