#pragma once
// Implicit Q-Learning (Kostrikov, Nair & Levine 2021, "Offline Reinforcement Learning with
// Implicit Q-Learning"), one policy per cluster on the pool relabelled by that cluster's
// reward. Networks: a twin Q(s, a) with Polyak-averaged targets, a separate V(s), and a
// tanh-squashed Gaussian actor; each is an MLP with `hidden` ReLU layers. One update, in the
// order the reference implementations run it:
//   1. V:     u = min(Q1_targ, Q2_targ)(s, a) - V(s),  L_V = mean(|tau - 1(u < 0)| u^2)
//   2. Q:     y = r + gamma (1 - terminal) V(s'),      L_Q = (mse(Q1, y) + mse(Q2, y)) / 2
//             then the targets move: theta_targ <- (1 - polyak) theta_targ + polyak theta
//   3. actor: w = min(exp(beta u), weight_clip),       L_pi = -mean(w log pi(a | s))
// V(s') is computed with the V of before step 1, so V(s) and V(s') are one forward.
// The actor's learning rate follows a cosine decay to 0 over `steps` (or stays constant).
// Our choices (state normalisation, reward scaling, terminals, eps) are in docs/iql.md.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "nn/adamw.h"
#include "nn/mlp.h"
#include "nn/rng.h"
#include "nn/types.h"
#include "policy/policy.h"
#include "util/config.h"

namespace prec::data {
struct Pool;
}

namespace prec::policy {

// Dataset actions are clipped to +-(1 - kActionEps) before atanh: D4RL-style pools hold
// actions at exactly +-1 (atanh = inf). 1e-3 bounds |atanh| by 3.8, as the reference does.
constexpr double kActionEps = 1e-3;
// The pool std of a state dimension is floored at this before dividing by it.
constexpr double kStateStdFloor = 1e-3;

struct IqlConfig {
  long steps = 0;                 // gradient steps of a full run
  int batch = 0;                  // transitions per step
  double lr = 0;                  // Adam learning rate of V, Q and (initially) the actor
  double gamma = 0;               // discount
  double expectile = 0;           // tau
  double temperature = 0;         // AWR beta
  double weight_clip = 0;         // max of exp(beta u)
  double polyak = 0;              // target update rate
  std::vector<int> hidden;        // hidden widths of actor, Q and V
  std::uint64_t seed = 0;         // network init and minibatch streams
  long checkpoint_every = 0;      // steps between checkpoints a pipeline writes (0 = none)
  std::string actor_lr_schedule;  // "cosine" (to 0 over steps) | "constant"
  bool normalize_states = false;  // z-score states with the pool mean/std
  std::string reward_scaling;     // "return_range" | "standardize" | "none"
  double log_std_min = 0;         // clamp of the actor's log std
  double log_std_max = 0;
  void validate() const;  // throws prec::Error naming the key and value
};
// Reads the `iql:` section (config/paper.yaml has every key with its comment).
IqlConfig iqlConfigFrom(const ConfigSection& section);

// Transitions, one column per sample. terminals: 1 where the episode ended by termination
// (the value of s' is then 0); a timeout is not a terminal. Episodes index the transitions
// (for reward scaling by trajectory returns).
struct IqlDataset {
  nn::Matrix states;                          // obs x N
  nn::Matrix actions;                         // act x N, in [-1, 1]
  nn::Matrix rewards;                         // 1 x N
  nn::Matrix next_states;                     // obs x N
  nn::Matrix terminals;                       // 1 x N, 0 or 1
  std::vector<std::int64_t> episode_starts;   // first transition of each episode
  std::vector<std::int64_t> episode_lengths;  // its transition count
  int obsDim() const { return int(states.rows()); }
  int actDim() const { return int(actions.rows()); }
  nn::Index size() const { return states.cols(); }
  void validate() const;  // shapes, finite values, terminals in {0, 1}, episodes cover [0, N)
};
// The pool's transitions with `rewards` (one per transition: the env reward or a cluster's
// relabelled one). Throws naming the sizes when rewards does not match the pool.
IqlDataset iqlDatasetFrom(const data::Pool& pool, const std::vector<float>& rewards);

// The affine map applied to every reward before training: r' = scale r + shift.
struct RewardScale {
  double scale = 1;
  double shift = 0;
};
// "return_range": scale = 1000 / (max - min episode return), shift 0; "standardize":
// (r - mean) / std; "none": identity. Throws when the returns (or rewards) do not spread.
RewardScale rewardScaleOf(const IqlDataset& data, const std::string& mode);

// The losses and statistics of the last step, for progress display.
struct IqlLosses {
  double value = 0;        // L_V
  double q = 0;            // L_Q
  double actor = 0;        // L_pi
  double mean_v = 0;       // mean V(s) of the batch
  double mean_weight = 0;  // mean AWR weight
  double actor_lr = 0;     // the actor's learning rate of this step
};

// The loss functions, each returning its value and writing dLoss/dInput: templated so the
// tests check them in double against finite differences. One column per sample.
// Expectile loss of u = target - v: writes dL/dv.
template <typename S>
double expectileLoss(const nn::ConstRefT<S>& target, const nn::ConstRefT<S>& v, double tau,
                     nn::RefT<S> dv);
// Mean squared error of q (1 x n) against y, halved for each of the twin heads: dL/dq.
template <typename S>
double twinQLoss(const nn::ConstRefT<S>& q1, const nn::ConstRefT<S>& q2, const nn::ConstRefT<S>& y,
                 nn::RefT<S> dq1, nn::RefT<S> dq2);
// log pi(a | s) of a tanh-squashed Gaussian whose pre-tanh mean and log std are the rows
// of out (2 act x n: mu on top, then log std, clamped to [logStdMin, logStdMax]) at the
// dataset actions (act x n, clipped to +-(1 - kActionEps)). Writes the log-probs (1 x n).
template <typename S>
void tanhGaussianLogProb(const nn::ConstRefT<S>& out, const nn::ConstRefT<S>& actions,
                         double logStdMin, double logStdMax, nn::RefT<S> logp);
// The AWR actor loss -mean(w log pi): writes dL/dout (2 act x n). w is 1 x n.
template <typename S>
double awrLoss(const nn::ConstRefT<S>& out, const nn::ConstRefT<S>& actions,
               const nn::ConstRefT<S>& weights, double logStdMin, double logStdMax,
               nn::RefT<S> dOut);

class IqlTrainer {
 public:
  // Copies the dataset (normalised states, scaled rewards); networks from config.seed.
  IqlTrainer(const IqlDataset& data, const IqlConfig& config);

  // One gradient step (V, then Q and the targets, then the actor) on a seeded minibatch.
  // Allocates nothing.
  void step();
  // n steps; onProgress (optional) sees the step count and the losses after each.
  void runSteps(long n, const std::function<void(long, const IqlLosses&)>& onProgress = {});
  long stepsDone() const { return steps_done_; }
  const IqlLosses& lastLosses() const { return losses_; }
  const IqlConfig& config() const { return config_; }

  // Everything a resumed run needs to continue bit for bit: networks, targets, optimiser
  // moments, minibatch RNG, step count. load throws naming the file when it was written by
  // a trainer of another shape, config or dataset size.
  void saveCheckpoint(const std::string& path) const;
  void loadCheckpoint(const std::string& path);

  // The deployable policy (deterministic action, state normalisation folded in).
  Policy policy() const;

  const RewardScale& rewardScale() const { return reward_scale_; }
  const nn::Vector& stateMean() const { return state_mean_; }
  const nn::Vector& stateInvStd() const { return state_inv_std_; }
  // FLOPs of one step's GEMMs (for the benchmark's GFLOPS figure).
  double flopsPerStep() const;

 private:
  void sampleBatch();
  void updateValue();  // step 1
  void updateQ();      // step 2 (and the Polyak target update)
  void updateActor();  // step 3
  double actorLr() const;
  std::uint64_t fingerprint() const;

  IqlConfig config_;
  int obs_dim_, act_dim_;
  nn::Index size_;
  // The training copy of the data: states normalised, rewards scaled, mask = 1 - terminal.
  nn::Matrix states_, actions_, next_states_;
  nn::Vector rewards_, masks_;
  nn::Vector state_mean_, state_inv_std_;
  RewardScale reward_scale_;

  nn::Mlp value_, q1_, q2_, q1_target_, q2_target_, actor_;
  nn::AdamW value_opt_, q1_opt_, q2_opt_, actor_opt_;
  nn::SplitMix64 batch_rng_;
  long steps_done_ = 0;
  IqlLosses losses_;

  // Workspaces of one step (sized once).
  std::vector<nn::Index> batch_index_;
  nn::Matrix sa_;                   // (obs + act) x B: Q input
  nn::Matrix v_in_;                 // obs x 2B: s then s' (one V forward)
  nn::Matrix actions_b_;            // act x B
  nn::Matrix rewards_b_, masks_b_;  // 1 x B
  nn::Matrix target_q_, next_v_, u_, dv_, y_, dq1_, dq2_, weights_, dactor_;
};

}  // namespace prec::policy
