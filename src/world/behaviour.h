#pragma once
// A behaviour generator: the policy that fills one tier of a trajectory pool. Each episode
// starts with beginEpisode(seed), which redraws whatever the behaviour randomises per
// episode (its noise, its target speed and style), so a pool is reproducible from its seed.
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "world/env.h"

namespace prec::world {

class Behaviour {
 public:
  virtual ~Behaviour() = default;
  virtual void beginEpisode(std::uint64_t seed) = 0;
  // The action for the env's current state (the env is not stepped here).
  virtual Eigen::VectorXd act(Env& env) = 0;
  // A short JSON object of the episode's drawn style, for the pool's metadata.
  virtual std::string episodeStyle() const { return "{}"; }
};

}  // namespace prec::world
