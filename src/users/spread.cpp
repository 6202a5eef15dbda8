#include "users/spread.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "robots/robot_info.h"
#include "users/scripted_users.h"
#include "util/error.h"
#include "util/rng.h"

namespace prec::users {
namespace {

std::vector<double> column(const Eigen::MatrixXd& m, int c) {
  return std::vector<double>(m.col(c).data(), m.col(c).data() + m.rows());
}

// Mean forward velocity of a segment (obs index of vx: the root_velocity range, docs/robots.md).
double meanForwardSpeed(const data::Pool& pool, std::int64_t j) {
  const SegmentView v = segmentView(pool, j);
  const int vx = forwardVelocityIndex(pool.env);
  double s = 0;
  for (int t = 0; t < v.length; ++t) s += v.obs[t * v.obs_dim + vx];
  return s / v.length;
}

}  // namespace

double percentile(std::vector<double> values, double q) {
  if (values.empty()) throw Error("percentile of an empty set");
  std::sort(values.begin(), values.end());
  const double pos = q / 100.0 * (values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - lo) * (values[hi] - values[lo]);
}

Eigen::MatrixXd describePool(const data::Pool& pool, const DescriptorConfig& p) {
  const auto n = static_cast<std::int64_t>(pool.segment_starts.size());
  Eigen::MatrixXd phi(n, 3);
  const std::vector<double> u = uniformWeights(pool.segment_length);
  for (std::int64_t j = 0; j < n; ++j)
    phi.row(j) = describe(p, segmentView(pool, j), u).transpose();
  return phi;
}

SpreadStats spreadOf(const Eigen::MatrixXd& phi, const std::array<std::string, 3>& names,
                     const SpreadThresholds& t) {
  if (phi.rows() < 2 || phi.cols() != 3)
    throw Error(msg("spread needs at least 2 segments x 3 descriptors, got ", phi.rows(), " x ",
                    phi.cols()));
  SpreadStats s;
  s.names = names;
  s.segments = static_cast<int>(phi.rows());
  // Plain loops: Eigen's vectorised reductions trip GCC 12's -Wmaybe-uninitialized here.
  const Eigen::Index n = phi.rows();
  s.mean.setZero();
  for (Eigen::Index i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) s.mean[c] += phi(i, c) / double(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (Eigen::Index i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        cov(a, b) += (phi(i, a) - s.mean[a]) * (phi(i, b) - s.mean[b]) / double(n - 1);
  for (int c = 0; c < 3; ++c) {
    s.std[c] = std::sqrt(cov(c, c));
    const auto col = column(phi, c);
    s.p05[c] = percentile(col, 5);
    s.p95[c] = percentile(col, 95);
  }
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) s.corr(a, b) = cov(a, b) / std::max(1e-12, s.std[a] * s.std[b]);
  for (int c = 0; c < 3; ++c) {
    if (s.std[c] < t.min_std)
      s.failures.push_back(msg(names[c], ": std ", s.std[c], " < ", t.min_std));
    if (s.p95[c] - s.p05[c] < t.min_range)
      s.failures.push_back(msg(names[c], ": p95-p05 ", s.p95[c] - s.p05[c], " < ", t.min_range));
  }
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b)
      if (std::abs(s.corr(a, b)) > t.max_abs_corr)
        s.failures.push_back(msg(names[a], " vs ", names[b], ": |corr| ", std::abs(s.corr(a, b)),
                                 " > ", t.max_abs_corr));
  s.pass = s.failures.empty();
  return s;
}

SpreadStats describeSpread(const data::Pool& pool, const DescriptorConfig& p,
                           const SpreadThresholds& t) {
  return spreadOf(describePool(pool, p), p.names, t);
}

std::string formatSpread(const SpreadStats& s) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(3);
  o << "descriptor spread over " << s.segments << " segments\n";
  o << std::left << std::setw(26) << "component"
    << "  mean    std  p05    p95    range\n";
  for (int c = 0; c < 3; ++c)
    o << std::left << std::setw(26) << s.names[c] << "  " << s.mean[c] << "  " << s.std[c] << "  "
      << s.p05[c] << "  " << s.p95[c] << "  " << s.p95[c] - s.p05[c] << "\n";
  o << "corr: (1,2) " << s.corr(0, 1) << "  (1,3) " << s.corr(0, 2) << "  (2,3) " << s.corr(1, 2)
    << "\n";
  o << "spread check (std >= 0.15, p95-p05 >= 0.5, |corr| <= 0.8): " << (s.pass ? "PASS" : "FAIL")
    << "\n";
  for (const auto& f : s.failures) o << "  " << f << "\n";
  return o.str();
}

DescriptorConfig calibrate(const data::Pool& pool, DescriptorConfig p, double speed_quantile) {
  const auto n = static_cast<std::int64_t>(pool.segment_starts.size());
  if (n < 20) throw Error(msg("calibration needs at least 20 segments, the pool has ", n));
  if (robots::robotInfo(p.env).descriptor_family == robots::DescriptorFamily::kHeading) {
    std::vector<double> speeds;
    for (std::int64_t j = 0; j < n; ++j) speeds.push_back(meanForwardSpeed(pool, j));
    p.target_speed = percentile(speeds, speed_quantile);
  }
  const std::vector<double> u = uniformWeights(pool.segment_length);
  std::array<std::vector<double>, 3> g;
  for (std::int64_t j = 0; j < n; ++j) {
    const Eigen::Vector3d raw = rawDescriptors(p, segmentView(pool, j), u);
    for (int c = 0; c < 3; ++c) g[c].push_back(std::log(p.eps + raw[c]));
  }
  for (int c = 0; c < 3; ++c) {
    // The midpoint of the 5th and 95th percentiles, not the median: a pool can hold a point
    // mass (e.g. cheetahs running on their backs, all at tilt pi) that would pin the median.
    const double lo = percentile(g[c], 5), hi = percentile(g[c], 95);
    p.squash[c].center = 0.5 * (lo + hi);
    const double range = hi - lo;
    p.squash[c].scale = std::max(1e-6, range / (2.0 * std::log(9.0)));
  }
  return p;
}

SegmentHalves splitSegmentsByEpisode(const data::Pool& pool, std::uint64_t seed) {
  // Segments per episode: segment_starts is sorted and no segment crosses an episode end.
  std::vector<std::vector<std::int64_t>> by_episode(pool.episodes.size());
  std::size_t e = 0;
  for (const std::int64_t start : pool.segment_starts) {
    while (e < pool.episodes.size() && start >= pool.episodes[e].start + pool.episodes[e].length)
      ++e;
    if (e == pool.episodes.size() || start < pool.episodes[e].start)
      throw Error(msg("spread split: segment start ", start, " is in no episode of the pool"));
    by_episode[e].push_back(start);
  }
  std::vector<std::size_t> order(by_episode.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  SplitMix64 rng(seed);
  for (std::size_t i = order.size(); i > 1; --i)  // Fisher-Yates
    std::swap(order[i - 1], order[rng.next() % i]);

  SegmentHalves h{pool, pool};
  h.fit.segment_starts.clear();
  h.check.segment_starts.clear();
  const std::size_t half = (pool.segment_starts.size() + 1) / 2;
  for (const std::size_t i : order) {
    auto& side = h.fit.segment_starts.size() < half ? h.fit : h.check;
    side.segment_starts.insert(side.segment_starts.end(), by_episode[i].begin(),
                               by_episode[i].end());
  }
  std::sort(h.fit.segment_starts.begin(), h.fit.segment_starts.end());
  std::sort(h.check.segment_starts.begin(), h.check.segment_starts.end());
  return h;
}

std::string formatCalibration(const DescriptorConfig& p) {
  const bool walker = robots::robotInfo(p.env).descriptor_family == robots::DescriptorFamily::kGait;
  const char* keys_w[3] = {"energy", "posture", "gait"};
  const char* keys_c[3] = {"posture", "direction", "speed"};
  std::ostringstream o;
  o << std::setprecision(5);
  o << "  " << p.env << ":\n    rate_tau: " << p.rate_tau << "\n";
  if (!walker) o << "    target_speed: " << p.target_speed << "\n";
  for (int c = 0; c < 3; ++c)
    o << "    " << (walker ? keys_w[c] : keys_c[c]) << ": {center: " << p.squash[c].center
      << ", scale: " << p.squash[c].scale << "}\n";
  return o.str();
}

}  // namespace prec::users
