#include "data/pool_import.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <tuple>
#include <utility>

#include <nlohmann/json.hpp>

#include "data/h5file.h"
#include "robots/robot_info.h"
#include "util/error.h"

namespace prec::data {

namespace {

// Whether a dataset of these dims can hold the robot's observations and actions.
bool fitsDims(const robots::RobotInfo& r, int obs_dim, int act_dim) {
  if (act_dim != r.act_dim) return false;
  return obs_dim == r.obs_dim ||
         std::count(r.dataset_obs_dims.begin(), r.dataset_obs_dims.end(), obs_dim) > 0;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// A robot named in free metadata text ("mujoco/hopper/expert-v0", "Ant-v5") as a whole word,
// so that "antmaze" is not the ant.
std::string envFromText(const std::string& text) {
  const std::string t = lower(text);
  auto boundary = [&](std::size_t i) {
    return i >= t.size() || !std::isalnum(static_cast<unsigned char>(t[i]));
  };
  for (const std::string& name : robots::robotNames()) {
    for (std::size_t at = t.find(name); at != std::string::npos; at = t.find(name, at + 1)) {
      if ((at == 0 || boundary(at - 1)) && boundary(at + name.size())) return name;
    }
  }
  return "";
}

// Metadata text is only a hint: a missing or non-string attribute gives "".
std::string rootText(const H5File& h, const char* attr) {
  try {
    return h.hasAttr("/", attr) ? h.attrString("/", attr) : "";
  } catch (const Error&) {
    return "";
  }
}

// A NaN or infinity read from a file would reach training unseen (only SPR's loss would
// notice): every value is checked at import, and the error names the dataset, row and column.
template <typename T>
void requireFinite(const H5File& h, const std::string& key, const std::vector<T>& values,
                   std::size_t cols) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw Error(msg(h.path(), ": key '", key, "' row ", i / cols, " column ", i % cols,
                      ": value ", values[i], " is not finite"));
}

Array<float> readMatrix(const H5File& h, const std::string& key, long long rows) {
  Array<float> a = h.read<float>(key, 2);
  if (rows >= 0 && static_cast<long long>(a.rows()) != rows)
    throw Error(msg(h.path(), ": key '", key, "' has ", a.rows(), " rows, expected ", rows));
  requireFinite(h, key, a.values, a.cols());
  return a;
}

std::vector<float> readRewards(const H5File& h, const std::string& key, long long rows) {
  std::vector<float> r = h.read1d<float>(key, rows);
  requireFinite(h, key, r, 1);
  return r;
}

void finish(Pool& p, const ImportConfig& config, const std::string& path) {
  p.segment_length = config.segment_length;
  p.rebuildSegments();
  p.code_version = codeVersion();
  try {
    p.validate();
  } catch (const Error& e) {
    throw Error(msg(path, ": ", e.what()));
  }
}

}  // namespace

std::string resolveEnv(const std::string& hint, int obs_dim, int act_dim,
                       const std::string& where) {
  std::vector<std::string> fits;
  for (const std::string& name : robots::robotNames())
    if (fitsDims(robots::robotInfo(name), obs_dim, act_dim)) fits.push_back(name);
  if (!hint.empty()) {
    if (!robots::isRobot(hint)) throw Error(msg(where, ": ", robots::unknownRobot(hint).what()));
    if (std::find(fits.begin(), fits.end(), hint) == fits.end())
      throw Error(msg(where, ": obs_dim ", obs_dim, " / act_dim ", act_dim, " do not match env '",
                      hint, "'"));
    return hint;
  }
  if (fits.size() == 1) return fits[0];
  const std::string dims = msg(where, ": obs_dim ", obs_dim, " / act_dim ", act_dim);
  if (fits.empty()) throw Error(msg(dims, " match none of ", robots::robotNameList()));
  std::string both;
  for (const std::string& name : fits) both += (both.empty() ? "" : " and ") + name;
  throw Error(msg(dims, " fit ", both, "; name the env (--env)"));
}

Pool importD4rl(const std::string& path, const ImportConfig& config) {
  H5File h = H5File::openRead(path);
  Pool p;
  Array<float> obs = readMatrix(h, "observations", -1);
  const auto n = static_cast<long long>(obs.rows());
  Array<float> act = readMatrix(h, "actions", n);
  p.obs_dim = static_cast<int>(obs.cols());
  p.act_dim = static_cast<int>(act.cols());
  p.env = resolveEnv(config.env, p.obs_dim, p.act_dim, path);
  p.observations = std::move(obs.values);
  p.actions = std::move(act.values);
  p.rewards = readRewards(h, "rewards", n);
  p.terminals = h.read1d<std::uint8_t>("terminals", n);
  // D4RL v0 files have no timeouts: every episode then ends on a terminal or the data end.
  p.timeouts = h.exists("timeouts") ? h.read1d<std::uint8_t>("timeouts", n)
                                    : std::vector<std::uint8_t>(n, 0);
  for (auto* flags : {&p.terminals, &p.timeouts})
    for (auto& f : *flags) f = f != 0;
  p.episodes = episodesFromFlags(p.rewards, p.terminals, p.timeouts, config.tier);
  if (h.exists("next_observations")) {
    p.next_observations = readMatrix(h, "next_observations", n).values;
    if (p.next_observations.size() != p.observations.size())
      throw Error(msg(path, ": key 'next_observations' has the wrong width"));
  } else {
    p.next_observations = p.observations;
    const std::size_t od = p.obs_dim;
    for (const Episode& e : p.episodes)
      for (std::int64_t i = e.start; i + 1 < e.start + e.length; ++i)
        std::copy_n(p.observations.begin() + (i + 1) * od, od,
                    p.next_observations.begin() + i * od);
  }
  for (auto [key, cols, out] : {std::make_tuple("infos/qpos", &p.nq, &p.qpos),
                                std::make_tuple("infos/qvel", &p.nv, &p.qvel)}) {
    if (!h.exists(key)) continue;
    Array<double> a = h.read<double>(key, 2);
    if (static_cast<long long>(a.rows()) != n)
      throw Error(msg(path, ": key '", key, "' has ", a.rows(), " rows, expected ", n));
    requireFinite(h, key, a.values, a.cols());
    *cols = static_cast<int>(a.cols());
    *out = std::move(a.values);
  }
  p.generator = nlohmann::json{{"imported", "d4rl"}, {"source", path}}.dump();
  finish(p, config, path);
  return p;
}

Pool importMinari(const std::string& path, const ImportConfig& config) {
  H5File h = H5File::openRead(path);
  std::vector<std::pair<long long, std::string>> groups;
  for (const auto& name : h.children("/")) {
    if (name.rfind("episode_", 0) != 0) continue;
    std::string digits = name.substr(8);
    if (digits.empty() || !std::all_of(digits.begin(), digits.end(), ::isdigit))
      throw Error(msg(path, ": group '", name, "' is not episode_<number>"));
    groups.emplace_back(std::stoll(digits), name);
  }
  if (groups.empty()) throw Error(msg(path, ": no episode_<id> groups (not a Minari file?)"));
  std::sort(groups.begin(), groups.end());
  Pool p;
  for (const auto& [id, g] : groups) {
    if (h.isGroup(g + "/observations"))
      throw Error(msg(path, ": key '", g,
                      "/observations' is a group: dict observation spaces "
                      "are not supported"));
    Array<float> obs = readMatrix(h, g + "/observations", -1);
    const auto t = static_cast<long long>(obs.rows()) - 1;
    if (t < 1)
      throw Error(msg(path, ": key '", g, "/observations' has ", obs.rows(),
                      " rows; an episode needs T+1 >= 2"));
    Array<float> act = readMatrix(h, g + "/actions", t);
    if (p.obs_dim == 0) {
      p.obs_dim = static_cast<int>(obs.cols());
      p.act_dim = static_cast<int>(act.cols());
    } else if (static_cast<int>(obs.cols()) != p.obs_dim ||
               static_cast<int>(act.cols()) != p.act_dim) {
      throw Error(msg(path, ": episode '", g, "' has dims ", obs.cols(), "/", act.cols(),
                      ", earlier episodes ", p.obs_dim, "/", p.act_dim));
    }
    auto rewards = readRewards(h, g + "/rewards", t);
    auto term = h.read1d<std::uint8_t>(g + "/terminations", t);
    auto trunc = h.read1d<std::uint8_t>(g + "/truncations", t);
    // Our episode index delimits episodes; a flag at the end keeps D4RL-style readers right.
    if (!term.back() && !trunc.back()) trunc.back() = 1;
    const std::size_t od = p.obs_dim;
    Episode e{static_cast<std::int64_t>(p.size()), t, config.tier, 0};
    for (long long i = 0; i < t; ++i) {
      if (term[i] && i + 1 < t)
        throw Error(msg(path, ": key '", g, "/terminations' is set at step ", i,
                        " before the episode's last step ", t - 1));
      e.ret += rewards[i];
      p.terminals.push_back(term[i] != 0);
      p.timeouts.push_back(i + 1 == t ? trunc[i] != 0 : 0);
    }
    p.observations.insert(p.observations.end(), obs.values.begin(), obs.values.end() - od);
    p.next_observations.insert(p.next_observations.end(), obs.values.begin() + od,
                               obs.values.end());
    p.actions.insert(p.actions.end(), act.values.begin(), act.values.end());
    p.rewards.insert(p.rewards.end(), rewards.begin(), rewards.end());
    p.episodes.push_back(e);
  }
  std::string hint = config.env;
  if (hint.empty()) hint = envFromText(rootText(h, "dataset_id"));
  if (hint.empty()) hint = envFromText(rootText(h, "env_spec"));
  p.env = resolveEnv(hint, p.obs_dim, p.act_dim, path);
  p.generator = nlohmann::json{{"imported", "minari"}, {"source", path}}.dump();
  finish(p, config, path);
  return p;
}

Pool importPool(const std::string& format, const std::string& path, const ImportConfig& config) {
  if (format == "d4rl") return importD4rl(path, config);
  if (format == "minari") return importMinari(path, config);
  throw Error(msg("--format '", format, "' is not one of d4rl, minari"));
}

}  // namespace prec::data
