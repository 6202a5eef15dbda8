#pragma once
// The per-cluster reward heads of PREC: for each of K clusters an ensemble of E MLPs
// (feature_dim -> 128 -> 128 -> 1, ReLU, dropout 0.1) on the frozen SPR features. The
// segment score R_ke(tau) is the mean over the segment of member e's per-step logits.
// Each member is trained on its own weighted BCE against y in {0, 0.5, 1}:
//   loss = sum_m weight_m * omega_{user(m), k} * BCE(sigmoid(R_ke(tau_m)), y_m)
// with AdamW. The label log-likelihood of a user under cluster k is the member mean
//   log L_ik = (1/E) sum_e sum_m weight_m (y_m R - softplus(R)),
// so training each member on its own loss ascends exactly the objective the E-step and the
// leaky ELBO use (see leaky_em.h). Templated on the scalar so tests can run in double.
// Under `aggregate: segments` the M-step runs once per distinct segment with the labels'
// coefficients summed (segment_aggregation.h); docs/learning.md says what that changes.
// Optionally (HeadEncoderConfig) one trainable encoder sits in front of every head, trained
// with them on their losses: PREC without SPR (docs/reward-models.md, "Ablations").
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "learning/labelled_segments.h"
#include "nn/adamw.h"
#include "nn/ensemble.h"
#include "util/config.h"

namespace prec::learning {

// How the M-step visits the labels (key aggregate).
//   kNone:     one forward and backward per label; minibatches of `batch` labels (the seed's).
//   kSegments: one per distinct labelled segment, its labels' coefficients summed;
//              minibatches of `batch` distinct segments.
enum class SegmentAggregation { kNone, kSegments };

// An encoder in front of the heads: input -> hidden... -> latent, ReLU and dropout after each
// hidden layer (the SPR encoder's shape), shared by every cluster and member. The M-step trains
// it on the sum over clusters of the member-mean loss (the objective the E-step scores), with
// AdamW at the heads' lr and weight_decay; scoring and rewards run it without dropout. Not a
// reward_heads: key: the PREC-noSPR ablation sets it from spr:. latent 0 = no encoder, the
// heads read their input directly (PREC).
struct HeadEncoderConfig {
  std::vector<int> hidden;
  int latent = 0;
  double dropout = 0;
};

// The reward_heads: section of a run config (config/paper.yaml documents every key).
struct RewardHeadConfig {
  int ensemble = 0;
  std::vector<int> hidden;
  double dropout = 0;
  double lr = 0;
  double weight_decay = 0;
  int batch = 0;  // labels (kNone) or distinct segments (kSegments) per minibatch; <= 0: all
  SegmentAggregation aggregate = SegmentAggregation::kNone;
  HeadEncoderConfig encoder;  // set in code, never read from reward_heads: (see above)
  // Threads over the K x E members in the M-step and the scores, each with one BLAS thread
  // (OpenBLAS's own count is restored after). The members are independent, so any count > 1
  // gives bit for bit the result of one thread on one BLAS thread. Set in code (the learner
  // gives it its BLAS thread budget), never read from reward_heads:. With an encoder the
  // members run on one thread: they add into its gradient in turn.
  int workers = 1;
};
// Every key is required; throws prec::Error naming the key and the file.
RewardHeadConfig rewardHeadConfigFrom(const ConfigSection& section);

template <typename S>
class RewardHeadsT {
 public:
  RewardHeadsT() = default;
  RewardHeadsT(const RewardHeadConfig& config, int feature_dim, int clusters, std::uint64_t seed);

  int numClusters() const { return static_cast<int>(heads_.size()); }
  int ensembleSize() const { return config_.ensemble; }
  // Rows of the input the heads read: the encoder's input when there is one.
  int inputDim() const;
  bool hasEncoder() const { return config_.encoder.latent > 0; }
  // The trainable encoder (only when hasEncoder()).
  nn::MlpT<S>& encoder() { return encoder_; }
  const nn::MlpT<S>& encoder() const { return encoder_; }
  const RewardHeadConfig& config() const { return config_; }
  nn::EnsembleT<S>& head(int k) { return heads_[k]; }
  const nn::EnsembleT<S>& head(int k) const { return heads_[k]; }

  // One epoch of the weighted M-step for every cluster: the labels (weight > 0), or under
  // kSegments the distinct segments they label, are shuffled with `seed` and cut into
  // minibatches; label m counts for cluster k with weight weight_m * omega(user_m, k). omega is
  // N x K. Both paths minimise the same mean over labels; at full batch their gradients agree.
  // Returns the mean training loss (per label, averaged over minibatches and members).
  double trainEpoch(const LabelledSegments& data, const Eigen::MatrixXd& omega, std::uint64_t seed);

  // Dropout-free segment scores: (K * E) x S, row k*E + e.
  Eigen::MatrixXd segmentScores(const LabelledSegments& data);
  // N x K matrix of log L_ik (member mean, dropout-free); a user with no label has 0. One
  // forward per segment, then a table look-up per label (userLogLikelihoodFromScores).
  Eigen::MatrixXd userLogLikelihood(const LabelledSegments& data);

  // Per-step reward of cluster k (the ensemble's mean logit), 1 x n, for relabelling. With an
  // encoder, `features` is the encoder's input.
  nn::MatrixT<S> stepRewards(int k, const nn::ConstRefT<S>& features);

  // FLOPs of forward + backward per labelled transition and per head member (for the bench).
  double trainFlopsPerStep() const;

 private:
  double trainEpochByLabel(const LabelledSegments& data, const Eigen::MatrixXd& omega,
                           std::uint64_t seed);
  double trainEpochBySegment(const LabelledSegments& data, const Eigen::MatrixXd& omega,
                             std::uint64_t seed);
  // Copies the segments' steps into x_ (grown, never shrunk) and returns them as one block.
  nn::ConstRefT<S> gather(const LabelledSegments& data, const int* segments, int count);
  // The steps of segments [start, start + count): the cache itself when S is float (no copy),
  // else a gathered copy.
  nn::ConstRefT<S> segmentRange(const LabelledSegments& data, int start, int count);
  // What the heads read for the columns x: x itself, or its encoding (with dropout when
  // training). x's storage must stay unchanged until the encoder's backward.
  nn::ConstRefT<S> headInput(const nn::ConstRefT<S>& x, bool training);
  // Member e's input gradient, into the encoder's output gradient (accumulated over members).
  void addEncodedGradient(const nn::ConstRefT<S>& dx, bool first);
  // Per-thread scratch of one member's pass.
  struct MemberScratch {
    nn::MatrixT<S> score, dScore, dStep;
    nn::VectorT<S> y, w;
    // The weighted segments of a minibatch (weightedSegmentsPass): their columns and sums.
    std::vector<int> kept;
    nn::MatrixT<S> x;
    nn::VectorT<S> wKept, yKept;
  };
  // True when a member's minibatch weights s.w contain zeros it can skip (no encoder, whose
  // gradient needs every column).
  bool skipsUnweighted(const nn::VectorT<S>& w) const;
  // One member's forward and backward on the weighted segments of x only (segment j: columns
  // [j t, (j + 1) t)), in the summed form: s.w, s.y hold W_j and Y_j, the loss is
  // scale sum_j (W_j softplus(x_j) - Y_j x_j). Under a hard partition (nu = 0) most segments of a
  // minibatch carry no weight for a member, and their pass would only add exact zeros to its
  // gradient. Writes the member's gradient (added to it when `accumulate`); returns the loss.
  double weightedSegmentsPass(nn::MlpT<S>& net, const nn::ConstRefT<S>& x, int t, double scale,
                              bool accumulate, MemberScratch& s);
  // Runs member(k, e, scratch) for every (cluster k, member e) on `workers` threads and adds
  // the doubles it returns to *sum in (k, e) order, so the sum is the same whatever the threads.
  template <typename MemberPass>
  void forEachMember(const MemberPass& member, double* sum);
  int memberWorkers() const;
  RewardHeadConfig config_;
  std::vector<nn::EnsembleT<S>> heads_;
  std::vector<nn::AdamWT<S>> optimizers_;  // one per (cluster, member): index k*E + e
  nn::MlpT<S> encoder_;                    // empty without an encoder
  nn::AdamWT<S> encoder_optimizer_;
  nn::MatrixT<S> dEncoded_;  // dLoss/d(encoder output) of the current pass
  // Workspaces reused across minibatches (no allocation after the first batch).
  nn::MatrixT<S> x_;
  nn::VectorT<S> y_;
  std::vector<MemberScratch> scratch_;  // one per member thread
  std::vector<double> memberLoss_;      // k*E + e
  std::vector<int> batchSegments_;
};

using RewardHeads = RewardHeadsT<float>;

}  // namespace prec::learning
