#pragma once
// The deployable policy: the IQL actor's deterministic action a = tanh(mu(s)), with the
// training-time state normalisation folded into the first layer (W' = W diag(1/std),
// b' = b - W' mean), so it takes raw observations. Only the mu rows of the actor's output
// layer are kept. act() allocates nothing after construction (the policy server calls it
// once per observation); it reuses one workspace, so a Policy is not shared across threads.
#include <string>

#include "nn/mlp.h"
#include "nn/serialize.h"
#include "nn/types.h"

namespace prec::policy {

class Policy {
 public:
  Policy() = default;
  // actor: obs -> ... -> 2 act (mu rows first, then log std); state_mean / state_inv_std:
  // the normalisation the actor was trained with (obs entries each).
  Policy(const nn::Mlp& actor, const nn::Vector& state_mean, const nn::Vector& state_inv_std);

  int obsDim() const { return obs_dim_; }
  int actDim() const { return act_dim_; }
  const nn::Mlp& net() const { return net_; }  // obs -> act (mu, before tanh)

  // One observation (obsDim floats) to one action (actDim floats in [-1, 1]).
  void act(const float* obs, float* action);
  // Columns of obs (obsDim x n) to columns of out (actDim x n).
  void actBatch(const nn::ConstRef& obs, nn::Ref out);

  void write(nn::ByteWriter& out) const;
  static Policy read(nn::ByteReader& in);
  void save(const std::string& path) const;  // kind "prec_policy"
  static Policy load(const std::string& path);

 private:
  void prepare();  // sizes the workspace for one observation
  nn::Mlp net_;
  int obs_dim_ = 0, act_dim_ = 0;
};

}  // namespace prec::policy
