#pragma once
// The random tier: every action component uniform in its actuator's ctrlrange.
#include <random>
#include <vector>

#include "world/behaviour.h"

namespace prec::world {

class RandomBehaviour : public Behaviour {
 public:
  explicit RandomBehaviour(const Env& env);
  void beginEpisode(std::uint64_t seed) override { rng_.seed(seed); }
  Eigen::VectorXd act(Env& env) override;

 private:
  std::vector<double> lo_, hi_;
  std::mt19937_64 rng_;
};

}  // namespace prec::world
