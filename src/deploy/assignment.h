#pragma once
// New-user assignment against the frozen cluster heads of a served bundle: the E-step of one
// user's labels (learning::assignNewUser), its confidence, the segments the user should label
// next to settle the assignment fastest, and a 2-D layout of users for the cluster map.
//
// Next segments: for each pool segment s the user has not labelled, the expected drop in the
// entropy of the user's responsibilities gamma if they labelled it (the mutual information of
// the label and the cluster),
//   IG(s) = H(gamma) - sum_y p(y) H(gamma | y),   p(y) = sum_k gamma_k p_k(y | s),
// with p_k(y | s) from cluster k's ensemble (member mean of the label log-likelihood, the same
// one the E-step sums), for y in {good, bad}. Segments where the heads agree gain nothing.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "learning/leaky_em.h"
#include "learning/reward_heads.h"
#include "learning/spr_features.h"
#include "nn/ensemble.h"

namespace prec::deploy {

struct UserLabels {
  std::vector<std::int64_t> segment;  // pool segment rows (rows of the feature cache)
  std::vector<float> value;           // 0, 0.5 or 1
};

struct NewUserAssignment {
  learning::UserAssignment e_step;  // gamma, log L_k, cluster
  double confidence = 0;            // gamma of the winning cluster, in [1/K, 1]
  int labels_used = 0;
  std::vector<std::int64_t> suggested;  // pool segment rows, best first
};

class ClusterAssigner {
 public:
  // heads[k]: cluster k's reward-head ensemble (all of one shape, input = the feature size);
  // pool: the SPR features of every pool segment, in pool segment order.
  ClusterAssigner(const std::vector<nn::Ensemble>& heads, learning::FeatureCache pool);

  int numClusters() const { return heads_.numClusters(); }
  int numSegments() const { return pool_.numSegments(); }

  // Throws prec::Error naming the field and value: fewer than min_labels labels ("labels: 3,
  // needs at least 5"), a segment row outside the pool, a value not in {0, 0.5, 1}, or
  // mismatched sizes. `suggest` next segments are returned (0 = none).
  NewUserAssignment assign(const UserLabels& labels, int min_labels, int suggest);

  // The `count` unlabelled segments of largest IG(s) (see above), best first; ties go to the
  // lower row.
  std::vector<std::int64_t> suggestSegments(const Eigen::VectorXd& gamma,
                                            const std::vector<std::int64_t>& labelled,
                                            int count) const;

 private:
  learning::RewardHeads heads_;
  learning::FeatureCache pool_;
  Eigen::MatrixXd log_p_good_, log_p_bad_;  // K x S: log p_k(y | s), normalised over y
};

// Entropy (nats) of a probability vector.
double entropy(const Eigen::VectorXd& p);

// 2-D coordinates (N x 2) of users from their N x K per-cluster log-likelihoods, for the
// cluster map when no preference weights are known: the per-user softmax (responsibilities) is
// projected on its two principal axes; with K = 1 every user sits at the origin. Deterministic
// (each axis's sign makes its largest-magnitude loading positive).
Eigen::MatrixXd embedUsers(const Eigen::MatrixXd& log_lik);

// A point on the preference 2-simplex (three weights summing to 1) as 2-D coordinates of an
// equilateral triangle with corners (0, 0), (1, 0) and (1/2, sqrt(3)/2).
Eigen::Vector2d simplexPoint(double w0, double w1, double w2);

}  // namespace prec::deploy
