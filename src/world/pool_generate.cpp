#include "world/pool_generate.h"

#include <yaml-cpp/yaml.h>

#include <memory>
#include <numeric>
#include <sstream>

#include "util/error.h"
#include "world/behaviour_random.h"

namespace prec::world {

namespace {

// SplitMix64: decorrelates the per-episode seeds derived from (pool seed, tier, episode).
std::uint64_t mixSeed(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

struct Reader {
  std::string where;
  YAML::Node node;
  YAML::Node at(const std::string& key) const {
    if (!node[key]) throw Error(msg(where, ": key '", key, "' is missing"));
    return node[key];
  }
  double num(const std::string& key) const {
    try {
      return at(key).as<double>();
    } catch (const YAML::Exception&) {
      throw Error(msg(where, ": key '", key, "' is not a number"));
    }
  }
  double numOr(const std::string& key, double fallback) const {
    return node[key] ? num(key) : fallback;
  }
  Range range(const std::string& key) const {
    YAML::Node r = at(key);
    if (!r.IsSequence() || r.size() != 2)
      throw Error(msg(where, ": key '", key, "' is not a [lo, hi] pair"));
    Range out{r[0].as<double>(), r[1].as<double>()};
    if (out.hi < out.lo) throw Error(msg(where, ": key '", key, "' has hi < lo"));
    return out;
  }
  Reader sub(const std::string& key) const { return {where + "." + key, at(key)}; }
};

MpcBehaviourSettings readTier(const Reader& env, const std::string& tier) {
  MpcBehaviourSettings s;
  Reader w = env.sub("weights");
  s.weights.vel = w.num("vel");
  s.weights.lateral = w.num("lateral");
  s.weights.height = w.num("height");
  s.weights.upright = w.num("upright");
  s.weights.ctrl = w.num("ctrl");
  s.weights.smooth = w.num("smooth");
  s.weights.fall_penalty = w.num("fall_penalty");
  s.weights.max_tilt = w.num("max_tilt");
  s.weights.max_height = w.numOr("max_height", 0.0);
  s.weights.progress = w.numOr("progress", 0.0);
  s.target_height = env.num("target_height");
  Reader t = env.sub(tier);
  Reader p = t.sub("planner");
  s.planner.horizon = static_cast<int>(p.num("horizon"));
  s.planner.knots = static_cast<int>(p.num("knots"));
  s.planner.samples = static_cast<int>(p.num("samples"));
  s.planner.noise = p.num("noise");
  s.planner.temperature = p.num("temperature");
  s.planner.substeps = static_cast<int>(p.num("substeps"));
  s.planner.euler = p.num("euler") != 0;
  s.planner.residual_decay = p.numOr("residual_decay", 1.0);
  s.speed = t.range("speed");
  s.lean = t.range("lean");
  s.ctrl_scale = t.range("ctrl_scale");
  s.smooth_scale = t.range("smooth_scale");
  s.action_noise = t.num("action_noise");
  if (t.node["prior"]) {
    // Relative prior paths are read from the source tree, like the default config.
    s.prior = t.at("prior").as<std::string>();
    if (!s.prior.empty() && s.prior[0] != '/') s.prior = msg(PREC_SOURCE_DIR, "/", s.prior);
  }
  return s;
}

std::string settingsJson(const MpcBehaviourSettings& s) {
  const auto& p = s.planner;
  const auto& w = s.weights;
  auto range = [](Range r) { return msg("[", r.lo, ",", r.hi, "]"); };
  return msg("{\"planner\":{\"horizon\":", p.horizon, ",\"knots\":", p.knots,
             ",\"samples\":", p.samples, ",\"noise\":", p.noise, ",\"temperature\":", p.temperature,
             ",\"substeps\":", p.substeps, ",\"euler\":", p.euler ? "true" : "false",
             ",\"residual_decay\":", p.residual_decay, "},\"weights\":{\"vel\":", w.vel,
             ",\"lateral\":", w.lateral, ",\"height\":", w.height, ",\"upright\":", w.upright,
             ",\"ctrl\":", w.ctrl, ",\"smooth\":", w.smooth, ",\"fall_penalty\":", w.fall_penalty,
             ",\"max_tilt\":", w.max_tilt, ",\"progress\":", w.progress,
             ",\"max_height\":", w.max_height, "},\"target_height\":", s.target_height,
             ",\"speed\":", range(s.speed), ",\"lean\":", range(s.lean),
             ",\"ctrl_scale\":", range(s.ctrl_scale), ",\"smooth_scale\":", range(s.smooth_scale),
             ",\"action_noise\":", s.action_noise, ",\"prior\":\"", s.prior, "\"}");
}

}  // namespace

GeneratorConfig loadGeneratorConfig(const std::string& yaml_path, const std::string& env) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const YAML::Exception& e) {
    throw Error(msg(yaml_path, ": cannot read YAML (", e.what(), ")"));
  }
  Reader r{yaml_path, root};
  Reader e = r.sub(env);
  return {readTier(e, "medium"), readTier(e, "expert")};
}

std::string defaultPoolConfig() {
  return msg(PREC_SOURCE_DIR, "/config/pools.yaml");
}

std::array<int, 3> parseMix(const std::string& text) {
  std::array<int, 3> mix{};
  std::istringstream in(text);
  char c1 = 0, c2 = 0;
  if (!(in >> mix[0] >> c1 >> mix[1] >> c2 >> mix[2]) || c1 != ':' || c2 != ':' ||
      in.peek() != EOF || mix[0] < 0 || mix[1] < 0 || mix[2] < 0 || mix[0] + mix[1] + mix[2] == 0)
    throw Error(msg("--mix '", text, "' is not random:medium:expert, e.g. 1:2:2"));
  return mix;
}

EpisodeStats runEpisode(Env& env, Behaviour& behaviour, std::uint64_t seed, int max_steps) {
  EpisodeStats s;
  env.reset(seed);
  const double x0 = env.xPosition();
  behaviour.beginEpisode(mixSeed(seed));
  for (int t = 0; t < max_steps; ++t) {
    StepResult r = env.step(behaviour.act(env));
    s.ret += r.reward;
    ++s.length;
    if (r.terminated) s.fell = true;
    if (r.terminated || r.truncated) break;
  }
  s.distance = env.xPosition() - x0;
  return s;
}

std::unique_ptr<Behaviour> makeTierBehaviour(const Env& env, const std::string& yaml_path, int tier,
                                             int threads) {
  if (tier == 0) return std::make_unique<RandomBehaviour>(env);
  if (tier != 1 && tier != 2) throw Error(msg("tier: value ", tier, " is not 0, 1 or 2"));
  GeneratorConfig cfg =
      loadGeneratorConfig(yaml_path.empty() ? defaultPoolConfig() : yaml_path, env.name());
  MpcBehaviourSettings s = tier == 1 ? cfg.medium : cfg.expert;
  s.planner.threads = threads;
  return std::make_unique<MpcBehaviour>(env, s);
}

data::Pool generatePool(const GenerateOptions& o,
                        const std::function<void(std::size_t)>& progress) {
  const std::string config = o.config_path.empty() ? defaultPoolConfig() : o.config_path;
  GeneratorConfig cfg = loadGeneratorConfig(config, o.env);
  cfg.medium.planner.threads = cfg.expert.planner.threads = o.threads;
  std::unique_ptr<Env> env = makeEnv(o.env);

  data::Pool pool;
  pool.env = o.env;
  pool.obs_dim = env->obsDim();
  pool.act_dim = env->actDim();
  pool.nq = o.infos ? env->model()->nq : 0;
  pool.nv = o.infos ? env->model()->nv : 0;
  pool.segment_length = o.segment_length;
  pool.seed = o.seed;
  pool.code_version = data::codeVersion();
  pool.generator = msg("{\"transitions\":", o.transitions, ",\"mix\":[", o.mix[0], ",", o.mix[1],
                       ",", o.mix[2], "],\"threads\":", o.threads, ",\"config\":\"", config,
                       "\",\"medium\":", settingsJson(cfg.medium),
                       ",\"expert\":", settingsJson(cfg.expert), "}");

  const int total_mix = std::accumulate(o.mix.begin(), o.mix.end(), 0);
  std::size_t assigned = 0;
  for (int tier = 0; tier < 3; ++tier) {
    // The last non-empty tier takes the rounding remainder.
    std::size_t budget =
        tier == 2 ? o.transitions - assigned : o.transitions * o.mix[tier] / total_mix;
    assigned += budget;
    if (budget == 0) continue;
    std::unique_ptr<Behaviour> behaviour;
    if (tier == 0)
      behaviour = std::make_unique<RandomBehaviour>(*env);
    else
      behaviour = std::make_unique<MpcBehaviour>(*env, tier == 1 ? cfg.medium : cfg.expert);
    std::size_t used = 0;
    for (std::uint64_t episode = 0; used < budget; ++episode) {
      const std::uint64_t seed = mixSeed(o.seed ^ mixSeed((std::uint64_t(tier) << 56) ^ episode));
      Eigen::VectorXd obs = env->reset(seed);
      behaviour->beginEpisode(mixSeed(seed));
      data::Episode e{static_cast<std::int64_t>(pool.size()), 0, static_cast<data::Tier>(tier), 0};
      for (bool done = false; !done;) {
        const mjData* d = env->data();
        if (o.infos) {
          pool.qpos.insert(pool.qpos.end(), d->qpos, d->qpos + pool.nq);
          pool.qvel.insert(pool.qvel.end(), d->qvel, d->qvel + pool.nv);
        }
        Eigen::VectorXd a = behaviour->act(*env);
        StepResult r = env->step(a);
        ++used;
        const bool cut = used == budget;
        for (int i = 0; i < pool.obs_dim; ++i) pool.observations.push_back(float(obs[i]));
        for (int i = 0; i < pool.act_dim; ++i) pool.actions.push_back(float(a[i]));
        for (int i = 0; i < pool.obs_dim; ++i) pool.next_observations.push_back(float(r.obs[i]));
        pool.rewards.push_back(float(r.reward));
        pool.terminals.push_back(r.terminated);
        pool.timeouts.push_back(!r.terminated && (r.truncated || cut));
        e.length += 1;
        e.ret += r.reward;
        obs = r.obs;
        done = r.terminated || r.truncated || cut;
        if (progress) progress(pool.size());
      }
      pool.episodes.push_back(e);
    }
  }
  pool.rebuildSegments();
  pool.validate();
  return pool;
}

}  // namespace prec::world
