#pragma once
// `prec pool generate`: runs the random, medium and expert behaviours on one robot and
// collects their transitions into a Pool. The mix splits the transition budget between the
// tiers (1:2:2 gives 20% random, 40% medium, 40% expert transitions, like concatenating
// D4RL's datasets in that proportion); the tier's last episode is cut at its budget and
// marked as a timeout. Deterministic for a seed, whatever the thread count.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "data/pool.h"
#include "util/config.h"
#include "world/behaviour_mpc.h"

namespace prec::world {

struct GeneratorConfig {
  MpcBehaviourConfig medium;
  MpcBehaviourConfig expert;
};

// One env's section of config/pools.yaml: both tiers' planner, cost weights and style
// ranges. A tier's `prior` is kept as written: relative to the project directory (the parent
// of the config file's folder), which generatePool and makeTierBehaviour resolve it against.
GeneratorConfig generatorConfigFrom(const ConfigSection& section);
// generatorConfigFrom on the env's section of a file; errors name the file, env and key.
GeneratorConfig loadGeneratorConfig(const std::string& yaml_path, const std::string& env);

// The generate: section of config/pools.yaml: the defaults of `prec pool generate`.
struct GenerateConfig {
  std::size_t transitions = 0;
  std::array<int, 3> mix{};  // random : medium : expert transitions
  int segment_length = 0;
  int threads = 0;
  int gzip = 0;  // HDF5 deflate level of the written file
};
GenerateConfig generateConfigFrom(const ConfigSection& section);

// One `prec pool generate` run.
struct GenerateRequest {
  std::string env;
  std::size_t transitions = 0;
  std::array<int, 3> mix{};  // random : medium : expert transitions
  std::uint64_t seed = 0;
  int threads = 0;
  int segment_length = 0;
  std::string config_path;  // config/pools.yaml: the env's section sets both tiers
  // Store infos/qpos and infos/qvel (float64 MuJoCo state before each step). Optional in
  // D4RL and unread by the product; off unless asked, it is ~40% of a pool's size.
  bool infos = false;
};

// Parses "1:2:2" (three non-negative integers, not all zero); throws naming the value.
std::array<int, 3> parseMix(const std::string& text);

// progress(done) is called after every transition with the running total.
data::Pool generatePool(const GenerateRequest& options,
                        const std::function<void(std::size_t)>& progress = {});

// Runs one behaviour for one episode from env.reset(reset_seed) and returns its
// (undiscounted) return and length; used by the tier-return checks and the benchmark.
struct EpisodeStats {
  double ret = 0;
  int length = 0;
  bool fell = false;
  double distance = 0;  // torso x displacement over the episode, m
};
EpisodeStats runEpisode(Env& env, Behaviour& behaviour, std::uint64_t seed, int max_steps);

// The tier's behaviour (1 medium, 2 expert) as the env's section of yaml_path sets it.
std::unique_ptr<Behaviour> makeTierBehaviour(const Env& env, const std::string& yaml_path, int tier,
                                             int threads);

}  // namespace prec::world
