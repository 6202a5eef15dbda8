#pragma once
// Seeded rollouts of any controller in one of our MuJoCo envs, for the welfare evaluation and
// the validation gate. The controller is a plain function of the observation, so callers need
// not know what produced it (an IQL actor, a fake in a test, a scripted gait).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace prec::world {

// Writes act_dim numbers for one obs_dim observation.
using ActionFn = std::function<void(const float* obs, float* action)>;

struct RolloutEpisode {
  std::uint64_t seed = 0;  // the env reset seed (episodeSeed)
  int max_steps = 0;       // the step budget this episode ran with
  // Column t is the observation before action t: obs_dim x T and act_dim x T, the same
  // memory layout as a pool's row-major T x dim segments. Actions are the controller's
  // outputs before the env clips them to its ctrlrange.
  Eigen::MatrixXf states;
  Eigen::MatrixXf actions;
  std::vector<double> rewards;  // T env rewards
  bool terminated = false;      // the robot's health rule failed
  // A NaN or infinite action, observation or reward ended the episode. The offending step
  // is not recorded, so states, actions and rewards hold finite numbers only.
  bool non_finite = false;
  std::string non_finite_detail;  // e.g. "step 12: action[1] is nan"

  int length() const { return static_cast<int>(states.cols()); }
  bool endedEarly() const { return terminated || non_finite; }
};

// The reset seed of episode e: nn::deriveSeed(seed, e).
std::uint64_t episodeSeed(std::uint64_t seed, int episode);

// Runs `episodes` episodes of at most `max_steps` steps each (0 = the env's own limit, 1000;
// a larger value is capped at it). A non-finite number ends its episode and is recorded
// there, never thrown. Throws prec::Error for an unknown env, episodes < 0 or max_steps < 0;
// exceptions from action_fn itself pass through.
std::vector<RolloutEpisode> rolloutEpisodes(const std::string& env_name, const ActionFn& action_fn,
                                            int episodes, std::uint64_t seed, int max_steps = 0);

// Per action dimension, the env's control range (actions outside are clipped by the env).
struct ActionBounds {
  Eigen::VectorXd low, high;
};
ActionBounds actionBounds(const std::string& env_name);

}  // namespace prec::world
