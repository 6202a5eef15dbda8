#pragma once
// A linear state-feedback policy u = W (obs - mean) / std, the form ARS trains (ars.h). The
// planner uses one as its prior: every rollout runs it in closed loop and samples only a
// residual around it, so short-horizon sampling no longer has to rediscover balance each step.
// Stored as YAML (env, obs_dim, act_dim, mean, std, weights row-major, plus free-form notes).
#include <string>

#include <Eigen/Core>

namespace prec::world {

struct LinearPolicy {
  std::string env;
  Eigen::MatrixXd weights;   // act_dim x obs_dim
  Eigen::VectorXd obs_mean;  // obs_dim
  Eigen::VectorXd obs_std;   // obs_dim, > 0

  int obsDim() const { return static_cast<int>(weights.cols()); }
  int actDim() const { return static_cast<int>(weights.rows()); }
  // Unclipped action for obs (obsDim values) into u (actDim values).
  void act(const double* obs, double* u) const;
  Eigen::VectorXd act(const Eigen::VectorXd& obs) const;
};

// A zero policy of the given shape (mean 0, std 1).
LinearPolicy zeroPolicy(const std::string& env, int obs_dim, int act_dim);

// `notes` lands as a `notes:` map of strings (training settings, returns), for the reader.
void saveLinearPolicy(const LinearPolicy& p, const std::string& path,
                      const std::vector<std::pair<std::string, std::string>>& notes = {});
// Throws prec::Error naming the file and the field on a missing, wrong-size or non-finite value.
LinearPolicy loadLinearPolicy(const std::string& path);

}  // namespace prec::world
