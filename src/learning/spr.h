#pragma once
// SPR pretraining of the shared state-action encoder (paper §3.2, appendix "SPR pretraining").
// Encoder (s,a) -> 256 -> 256 -> 128 with ReLU + dropout after each hidden layer; predictor
// z -> 256 -> obs_dim regressing s_{t+1} - s_t (MSE). AdamW on both, on every pool transition;
// labels are never used. Afterwards the predictor is dropped and the encoder frozen.
//
// Input normalisation (our choice, docs/nn.md): the encoder input (s, a) and the target
// s' - s are z-scored per dimension with the pool's mean and std (std floored at 1e-6, below
// which the dimension is only centred). The encoder keeps its input statistics, so callers
// always feed raw states and actions.
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "nn/adamw.h"
#include "nn/mlp.h"
#include "util/config.h"

namespace prec::data {
struct Pool;
}

namespace prec::learning {

// The spr: section of a run config (config/paper.yaml documents every key and its value).
struct SprConfig {
  std::vector<int> hidden;
  int latent = 0;
  double dropout = 0;
  int predictor_hidden = 0;
  double lr = 0;
  double weight_decay = 0;
  int batch = 0;
  int epochs = 0;
  std::uint64_t seed = 0;
  void validate() const;  // throws prec::Error naming the key and value
};
// Every key is required; throws prec::Error naming the key and the file.
SprConfig sprConfigFrom(const ConfigSection& section);

// Transitions as column-per-sample views: states and nextStates obs_dim x N, actions act_dim x N.
// A row-major N x dim buffer (the pool's layout) is exactly such a matrix: no copy needed.
struct SprTransitions {
  nn::ConstRef states;
  nn::ConstRef actions;
  nn::ConstRef nextStates;
};
SprTransitions poolTransitions(const data::Pool& pool);

// The frozen encoder: input statistics + the MLP. encode() runs in evaluation mode
// (no dropout), in chunks, and allocates only its output.
class Encoder {
 public:
  Encoder() = default;
  Encoder(nn::Mlp net, nn::Vector inputMean, nn::Vector inputInvStd, int obsDim, int actDim);
  int obsDim() const { return obsDim_; }
  int actDim() const { return actDim_; }
  int latentDim() const { return net_.outputDim(); }
  const nn::Mlp& net() const { return net_; }

  // z for each column (states.col(i), actions.col(i)) into out (latent x N).
  void encode(const nn::ConstRef& states, const nn::ConstRef& actions, nn::Ref out);
  nn::Matrix encode(const nn::ConstRef& states, const nn::ConstRef& actions);

  void write(nn::ByteWriter& out) const;
  static Encoder read(nn::ByteReader& in);
  void save(const std::string& path) const;  // kind "spr_encoder"
  static Encoder load(const std::string& path);

 private:
  static constexpr nn::Index kChunk = 4096;
  nn::Mlp net_;
  nn::Vector mean_, invStd_;
  int obsDim_ = 0, actDim_ = 0;
  nn::Matrix x_;
};

// Epoch-by-epoch trainer (the bench times one epoch of it).
class SprTrainer {
 public:
  SprTrainer(const SprTransitions& data, const SprConfig& config);
  // One pass over a fresh seeded permutation of all transitions, last partial batch included.
  // Returns the mean training MSE (normalised target units) over the epoch's samples.
  double runEpoch();
  int epochsDone() const { return epochs_; }
  nn::Index size() const { return inputs_.cols(); }
  // FLOPs of one epoch's forward + backward GEMMs (for the bench's GFLOPS figure).
  double flopsPerEpoch() const;
  Encoder encoder() const;

 private:
  SprConfig config_;
  nn::Matrix inputs_;   // (obs + act) x N, normalised
  nn::Matrix targets_;  // obs x N, normalised s' - s
  nn::Vector inMean_, inInvStd_;
  int obsDim_, actDim_;
  nn::Mlp encoder_, predictor_;
  nn::AdamW encoderOpt_, predictorOpt_;
  std::mt19937_64 rng_;
  std::vector<nn::Index> order_;
  nn::Matrix xb_, yb_, dPred_;
  int epochs_ = 0;
};

struct SprResult {
  Encoder encoder;
  std::vector<double> lossCurve;  // mean training loss per epoch
  double seconds = 0;
};
// Trains config.epochs epochs; onEpoch (optional) sees (epoch index, loss) after each.
SprResult trainSpr(const SprTransitions& data, const SprConfig& config,
                   const std::function<void(int, double)>& onEpoch = {});

}  // namespace prec::learning
