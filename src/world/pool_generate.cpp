#include "world/pool_generate.h"

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>

#include "util/error.h"
#include "util/rng.h"
#include "world/behaviour_random.h"

namespace prec::world {

namespace fs = std::filesystem;

namespace {

// One SplitMix64 draw: decorrelates the per-episode seeds derived from (pool seed, tier,
// episode).
std::uint64_t mixSeed(std::uint64_t x) {
  return SplitMix64(x).next();
}

double optional(const ConfigSection& section, const std::string& key) {
  return section.has(key) ? section.get<double>(key) : 0.0;  // absent = 0 = off
}

Range rangeOf(const ConfigSection& section, const std::string& key) {
  const auto v = section.get<std::vector<double>>(key);
  if (v.size() != 2) section.fail(key, "is not a [lo, hi] pair");
  if (v[1] < v[0]) section.fail(key, "has hi < lo");
  return {v[0], v[1]};
}

MpcBehaviourConfig tierConfigFrom(const ConfigSection& env, const ConfigSection& t) {
  MpcBehaviourConfig s;
  const ConfigSection w = env.sub("weights");
  s.weights.vel = w.get<double>("vel");
  s.weights.lateral = w.get<double>("lateral");
  s.weights.height = w.get<double>("height");
  s.weights.upright = w.get<double>("upright");
  s.weights.ctrl = w.get<double>("ctrl");
  s.weights.smooth = w.get<double>("smooth");
  s.weights.fall_penalty = w.get<double>("fall_penalty");
  s.weights.max_tilt = w.get<double>("max_tilt");
  s.weights.max_height = optional(w, "max_height");
  s.weights.progress = optional(w, "progress");
  s.target_height = env.get<double>("target_height");
  const ConfigSection p = t.sub("planner");
  s.planner.horizon = p.get<int>("horizon");
  s.planner.knots = p.get<int>("knots");
  s.planner.samples = p.get<int>("samples");
  s.planner.noise = p.get<double>("noise");
  s.planner.temperature = p.get<double>("temperature");
  s.planner.substeps = p.get<int>("substeps");
  s.planner.euler = p.get<int>("euler") != 0;
  s.speed = rangeOf(t, "speed");
  s.lean = rangeOf(t, "lean");
  s.ctrl_scale = rangeOf(t, "ctrl_scale");
  s.smooth_scale = rangeOf(t, "smooth_scale");
  s.action_noise = t.get<double>("action_noise");
  // The residual decay exists only around a prior (a key without one is rejected as unread).
  if (t.has("prior")) {
    s.prior = t.get<std::string>("prior");
    s.planner.residual_decay = p.get<double>("residual_decay");
  } else {
    s.planner.residual_decay = 1;  // unused without a prior
  }
  p.rejectUnknown();
  return s;
}

// The project directory of a config file: the parent of its folder (config/pools.yaml in a
// checkout or in the installed share/prec). Relative data paths in the file are under it.
fs::path projectDirOf(const std::string& config_path) {
  return fs::absolute(config_path).lexically_normal().parent_path().parent_path();
}

// A path as it is stored in a pool's metadata: relative to the project directory, or its
// file name when it lies outside (never an absolute path of the machine that made it).
std::string projectRelative(const std::string& path, const fs::path& project) {
  if (path.empty()) return path;
  const fs::path rel = fs::absolute(path).lexically_normal().lexically_relative(project);
  if (rel.empty() || *rel.begin() == "..") return fs::path(path).filename().string();
  return rel.string();
}

// The behaviour's config with its prior path resolved against the project directory.
MpcBehaviourConfig resolved(MpcBehaviourConfig s, const fs::path& project) {
  if (!s.prior.empty() && fs::path(s.prior).is_relative()) s.prior = (project / s.prior).string();
  return s;
}

nlohmann::ordered_json settingsJson(const MpcBehaviourConfig& s) {
  const auto& p = s.planner;
  const auto& w = s.weights;
  auto range = [](Range r) { return nlohmann::ordered_json::array({r.lo, r.hi}); };
  return {{"planner",
           {{"horizon", p.horizon},
            {"knots", p.knots},
            {"samples", p.samples},
            {"noise", p.noise},
            {"temperature", p.temperature},
            {"substeps", p.substeps},
            {"euler", p.euler},
            {"residual_decay", p.residual_decay}}},
          {"weights",
           {{"vel", w.vel},
            {"lateral", w.lateral},
            {"height", w.height},
            {"upright", w.upright},
            {"ctrl", w.ctrl},
            {"smooth", w.smooth},
            {"fall_penalty", w.fall_penalty},
            {"max_tilt", w.max_tilt},
            {"progress", w.progress},
            {"max_height", w.max_height}}},
          {"target_height", s.target_height},
          {"speed", range(s.speed)},
          {"lean", range(s.lean)},
          {"ctrl_scale", range(s.ctrl_scale)},
          {"smooth_scale", range(s.smooth_scale)},
          {"action_noise", s.action_noise},
          {"prior", s.prior}};
}

}  // namespace

GeneratorConfig generatorConfigFrom(const ConfigSection& section) {
  GeneratorConfig c{tierConfigFrom(section, section.sub("medium")),
                    tierConfigFrom(section, section.sub("expert"))};
  section.rejectUnknown();
  return c;
}

GeneratorConfig loadGeneratorConfig(const std::string& yaml_path, const std::string& env) {
  return generatorConfigFrom(Config::load(yaml_path).section(env));
}

GenerateConfig generateConfigFrom(const ConfigSection& section) {
  GenerateConfig c;
  const long long transitions = section.get<long long>("transitions");
  if (transitions <= 0) section.fail("transitions", "is not positive");
  c.transitions = static_cast<std::size_t>(transitions);
  const auto mix = section.get<std::vector<int>>("mix");
  if (mix.size() != 3 || mix[0] < 0 || mix[1] < 0 || mix[2] < 0 || mix[0] + mix[1] + mix[2] == 0)
    section.fail("mix", "is not [random, medium, expert] (non-negative, not all zero)");
  c.mix = {mix[0], mix[1], mix[2]};
  c.segment_length = section.get<int>("segment_length");
  if (c.segment_length < 2) section.fail("segment_length", "is not >= 2");
  c.threads = section.get<int>("threads");
  if (c.threads < 1) section.fail("threads", "is not >= 1");
  c.gzip = section.get<int>("gzip");
  if (c.gzip < 0 || c.gzip > 9) section.fail("gzip", "is not in 0..9");
  section.rejectUnknown();
  return c;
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
  const GeneratorConfig cfg = loadGeneratorConfig(yaml_path, env.name());
  MpcBehaviourConfig s = resolved(tier == 1 ? cfg.medium : cfg.expert, projectDirOf(yaml_path));
  s.planner.threads = threads;
  return std::make_unique<MpcBehaviour>(env, s);
}

data::Pool generatePool(const GenerateRequest& o,
                        const std::function<void(std::size_t)>& progress) {
  const GeneratorConfig written = loadGeneratorConfig(o.config_path, o.env);
  const fs::path project = projectDirOf(o.config_path);
  GeneratorConfig cfg{resolved(written.medium, project), resolved(written.expert, project)};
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
  pool.generator = nlohmann::ordered_json{{"transitions", o.transitions},
                                          {"mix", {o.mix[0], o.mix[1], o.mix[2]}},
                                          {"threads", o.threads},
                                          {"config", projectRelative(o.config_path, project)},
                                          {"medium", settingsJson(written.medium)},
                                          {"expert", settingsJson(written.expert)}}
                       .dump();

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
