#pragma once
// How much of the descriptors phi a linear read-out of segment features recovers: the
// evidence for what the frozen SPR features carry of phi (docs/results-clustering.md, "Why
// PREC trails at K = 3"). A reward head scores a segment by the mean over its steps of a
// function of the step's features, so a linear head on the segment-mean features is the
// simplest such read-out; the MLP heads can express more, so this is a lower bound on what
// they could recover. It reads ground truth (phi) and lives on the eval side.
//
// Fit on one half of the pool's segments and score on the other, split by whole episodes
// (users::splitSegmentsByEpisode): segments of one episode are alike, so a shared episode
// would let the score see what the fit saw.
#include "util/eigen_warnings.h"  // before any Eigen header

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "data/pool.h"
#include "learning/spr.h"
#include "users/descriptors.h"

namespace prec::eval {

// Which segment statistics of the raw (s, a) segmentMeanInputs returns.
enum class InputStatistics {
  kMeans,                  // the mean over the segment's steps of [obs, act]
  kMeansAndSquares,        // and of their element-wise squares
  kSquaresAndDifferences,  // and of the squared step differences (x_t - x_{t-1})^2, t >= 1
};
// Row s: segment s's statistics, blocks in the order above (S x (obs + act) times 1, 2 or 3).
// The step differences are averaged over the segment's T - 1 consecutive pairs.
Eigen::MatrixXd segmentMeanInputs(const data::Pool& pool, InputStatistics statistics);

// Ridge regression of every column of y on x with an intercept, fitted on (x_fit, y_fit), the
// columns of x z-scored with the fit rows' mean and std (a constant column is left at 0), the
// penalty `ridge` * ||b||^2 on the slopes only. Returns, per column of y, the R^2 on the check
// rows: 1 - SSE / SST with SST about the check rows' own mean (so predicting the fit mean scores
// at most 0). Throws prec::Error naming the argument when shapes disagree, ridge < 0 or a side
// has fewer than 2 rows.
std::vector<double> ridgeHeldOutR2(const Eigen::MatrixXd& x_fit, const Eigen::MatrixXd& y_fit,
                                   const Eigen::MatrixXd& x_check, const Eigen::MatrixXd& y_check,
                                   double ridge);

// One pool's probe: held-out R^2 of each descriptor from six feature sets.
struct DescriptorProbe {
  std::string env;
  std::array<std::string, 3> descriptors;
  int fit_segments = 0, check_segments = 0;
  std::uint64_t seed = 0;
  double ridge = 0;
  // R^2 per descriptor from the segment means of: the SPR features; (s, a); (s, a) and their
  // squares; SPR features, (s, a) and squares together; (s, a), squares and squared step
  // differences (the dynamics a per-step read-out of (s, a) cannot see); all of those together
  // (what PREC+ with features: spr+input-moments+step-differences gives its heads).
  std::array<double, 3> spr{}, inputs{}, input_moments{}, spr_and_moments{}, step_differences{},
      everything{};
};

// The probe of `encoder` on `pool`: the segments split in halves by episode with `seed`,
// phi by `descriptors` (uniform step weights, as the clean labels use).
DescriptorProbe probeDescriptors(const data::Pool& pool, learning::Encoder& encoder,
                                 const users::DescriptorConfig& descriptors, std::uint64_t seed,
                                 double ridge);
// A markdown table of the probe, one row per descriptor.
std::string formatProbe(const DescriptorProbe& p);

}  // namespace prec::eval
