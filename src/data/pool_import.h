#pragma once
// Imports D4RL and Minari HDF5 files (layouts in docs/pools.md, Import) into a Pool, so users
// who have those datasets can run PREC on them. Imported episodes carry the tier given in
// the config (default unknown, 255), since neither format records the behaviour tier.
#include <string>

#include "data/pool.h"

namespace prec::data {

struct ImportConfig {
  std::string env;  // empty: inferred from the file's metadata or its dims
  Tier tier = Tier::kUnknown;
  int segment_length = 50;
};

// D4RL: root observations/actions/rewards/terminals[/timeouts][/next_observations]
// [/infos/qpos, infos/qvel]. Without next_observations, s' is the next row inside an
// episode and a copy of s at an episode end (where D4RL's qlearning_dataset drops it anyway).
Pool importD4rl(const std::string& path, const ImportConfig& config = {});
// Minari: main_data.hdf5 with groups episode_<id> holding observations (T+1 rows), actions,
// rewards, terminations, truncations. Episodes are taken in numeric id order.
Pool importMinari(const std::string& path, const ImportConfig& config = {});
// format is "d4rl" or "minari"; throws prec::Error naming the value otherwise.
Pool importPool(const std::string& format, const std::string& path,
                const ImportConfig& config = {});

// The registered robot whose (obs_dim, act_dim) these are (robots::RobotInfo: obs_dim or one of
// dataset_obs_dims, so ant accepts 27 or D4RL's 111), checked against `hint` when given.
// walker2d and halfcheetah share dims, so a hint is then required.
std::string resolveEnv(const std::string& hint, int obs_dim, int act_dim, const std::string& where);

}  // namespace prec::data
