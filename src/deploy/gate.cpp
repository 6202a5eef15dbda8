#include "deploy/gate.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "util/error.h"

namespace prec::deploy {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Columns per call of a batch callback: bounds the memory of an MLP's activations on a
// 100k-transition pool.
constexpr Eigen::Index kBatchColumns = 4096;

std::string number(double v) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

ValidationCheck check(const char* name, double threshold, double value, bool passed,
                      std::string detail) {
  return ValidationCheck{name, threshold, value, passed, std::move(detail)};
}

// The policy's actions on every pool state, in batches.
Eigen::MatrixXf poolActions(const GateCluster& c, const Eigen::MatrixXf& states, int act_dim) {
  Eigen::MatrixXf out(act_dim, states.cols());
  Eigen::MatrixXf in, batch;
  for (Eigen::Index start = 0; start < states.cols(); start += kBatchColumns) {
    const Eigen::Index n = std::min(kBatchColumns, states.cols() - start);
    in = states.middleCols(start, n);
    batch.resize(act_dim, n);
    c.policy_batch(in, batch);
    if (batch.rows() != act_dim || batch.cols() != n)
      throw Error(msg("gate: cluster ", c.index, ": policy_batch returned ", batch.rows(), " x ",
                      batch.cols(), " actions for ", n, " states, expected ", act_dim, " x ", n));
    out.middleCols(start, n) = batch;
  }
  return out;
}

// The cluster's learned reward of every (states, actions) pair, in batches.
Eigen::VectorXf rewardsOf(const GateCluster& c, const Eigen::MatrixXf& states,
                          const Eigen::MatrixXf& actions, const char* what) {
  Eigen::VectorXf out(states.cols());
  Eigen::MatrixXf s, a;
  for (Eigen::Index start = 0; start < states.cols(); start += kBatchColumns) {
    const Eigen::Index n = std::min(kBatchColumns, states.cols() - start);
    s = states.middleCols(start, n);
    a = actions.middleCols(start, n);
    const Eigen::VectorXf r = c.reward(s, a);
    if (r.size() != n)
      throw Error(msg("gate: cluster ", c.index, ": reward returned ", r.size(), " values for ", n,
                      " ", what, " steps"));
    out.segment(start, n) = r;
  }
  return out;
}

double sumOf(const Eigen::VectorXf& r) {
  return r.cast<double>().sum();
}

// Mean reward of the transitions whose group (a tier, or in/out of a segment) is g, "n/a" if
// there are none; steps counts them.
template <typename G>
std::string groupMean(const Eigen::VectorXf& rewards, const std::vector<G>& group, G g) {
  double sum = 0;
  long steps = 0;
  for (Eigen::Index i = 0; i < rewards.size(); ++i)
    if (group[i] == g) sum += rewards[i], ++steps;
  return msg(number(steps ? sum / steps : kNaN), " (", steps, " steps)");
}

// `actions` receives the policy's actions over the pool's states (left empty without a policy).
ClusterGateResult gateCluster(const GateConfig& config, const std::string& env,
                              const PoolTransitions& pool, const world::ActionBounds& bounds,
                              const GateCluster& c, Eigen::MatrixXf& actions) {
  ClusterGateResult out;
  out.index = c.index;
  out.users = c.users;
  out.empty = c.users.empty();
  const bool has_policy = c.policy_batch && c.policy_act && c.reward;
  if (!has_policy) {
    if (out.empty) return out;  // an empty cluster without a policy: reported, not validated
    throw Error(
        msg("gate: cluster ", c.index, ": policy_batch, policy_act and reward are required"));
  }
  std::vector<ValidationCheck>& checks = out.validation.checks;

  actions = poolActions(c, pool.states, static_cast<int>(bounds.low.size()));
  checks.push_back(checkActionsFinite(actions));
  checks.push_back(checkActionsInBounds(actions, bounds));

  const std::vector<world::RolloutEpisode> rollouts = world::rolloutEpisodes(
      env, c.policy_act, config.rollout_episodes, config.rollout_seed, config.rollout_max_steps);
  checks.push_back(checkRolloutsFinite(rollouts));
  checks.push_back(checkTerminationRate(rollouts, config.max_termination_rate));

  double own_sum = 0;
  long own_steps = 0;
  for (const world::RolloutEpisode& ep : rollouts) {
    own_sum += sumOf(rewardsOf(c, ep.states, ep.actions, "rollout"));
    own_steps += ep.length();
  }
  const Eigen::VectorXf pool_rewards = rewardsOf(c, pool.states, pool.actions, "pool");
  checks.push_back(checkRewardMargin(own_steps > 0 ? own_sum / own_steps : kNaN, own_steps,
                                     sumOf(pool_rewards) / pool.states.cols(), config.reward_margin,
                                     poolRewardBreakdown(pool_rewards, pool)));
  checks.push_back(checkHeldOutAccuracy(c.heldout, config.min_heldout_accuracy));

  out.validation.passed =
      std::all_of(checks.begin(), checks.end(), [](const ValidationCheck& v) { return v.passed; });
  return out;
}

// Table cells may not hold a raw '|' or a line break.
std::string cell(const std::string& text) {
  std::string out;
  for (char ch : text) {
    if (ch == '|')
      out += "\\|";
    else if (ch == '\n')
      out += ' ';
    else
      out += ch;
  }
  return out;
}

std::string joinUsers(const std::vector<std::string>& users) {
  if (users.empty()) return "none";
  std::string out;
  for (std::size_t i = 0; i < users.size(); ++i) out += (i ? ", " : "") + users[i];
  return out;
}

// The report's section on how differently the policies act (GateResult::action_distance).
std::string actionDistanceTable(const GateResult& result) {
  const Eigen::Index k = result.action_distance.rows();
  if (k == 0 || result.pool_action_distance.size() != k) return "";
  std::ostringstream md;
  md << "## How differently the policies act\n\n";
  md << "Mean |a_i - a_j| per action entry over the pool's states (actions in [-1, 1] per "
        "joint); the last column against the pool's own actions. Policies that act alike are "
        "one policy validated several times. Not a check.\n\n";
  md << "| cluster |";
  for (Eigen::Index j = 0; j < k; ++j) md << " " << result.clusters[j].index << " |";
  md << " pool actions |\n|---|";
  for (Eigen::Index j = 0; j <= k; ++j) md << "---|";
  md << "\n";
  for (Eigen::Index i = 0; i < k; ++i) {
    md << "| " << result.clusters[i].index << " |";
    for (Eigen::Index j = 0; j < k; ++j) md << " " << number(result.action_distance(i, j)) << " |";
    md << " " << number(result.pool_action_distance[i]) << " |\n";
  }
  md << "\n";
  return md.str();
}

}  // namespace

GateConfig gateConfigFrom(const ConfigSection& section) {
  GateConfig c;
  c.rollout_episodes = section.get<int>("rollout_episodes");
  c.rollout_max_steps = section.get<int>("rollout_max_steps");
  c.rollout_seed = section.get<std::uint64_t>("rollout_seed");
  c.max_termination_rate = section.get<double>("max_termination_rate");
  c.min_heldout_accuracy = section.get<double>("min_heldout_accuracy");
  c.heldout_share = section.get<double>("heldout_share");
  c.reward_margin = section.get<double>("reward_margin");
  section.rejectUnknown();
  if (c.rollout_episodes < 1) section.fail("rollout_episodes", "must be >= 1");
  if (c.rollout_max_steps < 1) section.fail("rollout_max_steps", "must be >= 1");
  if (!(c.max_termination_rate >= 0 && c.max_termination_rate <= 1))
    section.fail("max_termination_rate", "must be in [0, 1]");
  if (!(c.min_heldout_accuracy >= 0 && c.min_heldout_accuracy <= 1))
    section.fail("min_heldout_accuracy", "must be in [0, 1]");
  if (!(c.heldout_share > 0 && c.heldout_share < 1))
    section.fail("heldout_share", "must be in (0, 1): the gate needs held-out labels");
  if (!std::isfinite(c.reward_margin)) section.fail("reward_margin", "must be a finite number");
  return c;
}

PoolTransitions poolTransitions(const data::Pool& pool) {
  const std::size_t n = pool.size();
  if (pool.obs_dim < 1 || pool.observations.size() != n * pool.obs_dim)
    throw Error(msg("pool: observations has ", pool.observations.size(), " values for ", n,
                    " transitions of obs_dim ", pool.obs_dim));
  if (pool.act_dim < 1 || pool.actions.size() != n * pool.act_dim)
    throw Error(msg("pool: actions has ", pool.actions.size(), " values for ", n,
                    " transitions of act_dim ", pool.act_dim));
  const Eigen::Index cols = static_cast<Eigen::Index>(n);
  PoolTransitions out;
  out.states = Eigen::Map<const Eigen::MatrixXf>(pool.observations.data(), pool.obs_dim, cols);
  out.actions = Eigen::Map<const Eigen::MatrixXf>(pool.actions.data(), pool.act_dim, cols);
  out.tier.assign(n, data::Tier::kUnknown);
  for (const data::Episode& e : pool.episodes)
    for (std::int64_t i = e.start; i < e.start + e.length && i < cols; ++i) out.tier[i] = e.tier;
  out.in_segment.assign(n, 0);
  for (const std::int64_t s : pool.segment_starts)
    for (std::int64_t i = s; i < s + pool.segment_length && i < cols; ++i) out.in_segment[i] = 1;
  return out;
}

std::string poolRewardBreakdown(const Eigen::VectorXf& rewards, const PoolTransitions& pool) {
  const auto n = static_cast<std::size_t>(rewards.size());
  if (!pool.tier.empty() && pool.tier.size() != n)
    throw Error(msg("gate: pool: ", pool.tier.size(), " tiers for ", n, " rewards"));
  if (!pool.in_segment.empty() && pool.in_segment.size() != n)
    throw Error(msg("gate: pool: ", pool.in_segment.size(), " segment flags for ", n, " rewards"));
  std::string out;
  if (!pool.tier.empty()) {
    out += "pool by tier:";
    const char* sep = " ";
    for (const data::Tier t :
         {data::Tier::kRandom, data::Tier::kMedium, data::Tier::kExpert, data::Tier::kUnknown}) {
      if (std::find(pool.tier.begin(), pool.tier.end(), t) == pool.tier.end()) continue;
      out += msg(sep, data::tierName(t), " ", groupMean(rewards, pool.tier, t));
      sep = ", ";
    }
  }
  if (!pool.in_segment.empty()) {
    out += out.empty() ? "pool: " : "; ";
    out += msg("inside labelling segments ", groupMean<std::uint8_t>(rewards, pool.in_segment, 1),
               ", outside them (never labelled) ",
               groupMean<std::uint8_t>(rewards, pool.in_segment, 0));
  }
  return out;
}

ValidationCheck checkActionsFinite(const Eigen::MatrixXf& actions) {
  long bad = 0;
  Eigen::Index first_col = -1, first_row = -1;
  for (Eigen::Index j = 0; j < actions.cols(); ++j)
    for (Eigen::Index i = 0; i < actions.rows(); ++i)
      if (!std::isfinite(actions(i, j))) {
        if (bad++ == 0) first_col = j, first_row = i;
      }
  std::string detail = msg(bad, " non-finite of ", actions.size(), " action entries over ",
                           actions.cols(), " pool states");
  if (bad > 0)
    detail += msg("; first: state ", first_col, ", action[", first_row,
                  "] = ", actions(first_row, first_col));
  return check(kCheckActionsFinite, 0, static_cast<double>(bad), bad == 0, detail);
}

ValidationCheck checkActionsInBounds(const Eigen::MatrixXf& actions,
                                     const world::ActionBounds& bounds) {
  if (actions.rows() != bounds.low.size())
    throw Error(msg("gate: actions have ", actions.rows(), " rows, the env has ", bounds.low.size(),
                    " actuators"));
  double worst = 0;  // largest distance outside the range, over the finite entries
  Eigen::Index worst_col = -1, worst_row = -1;
  for (Eigen::Index j = 0; j < actions.cols(); ++j)
    for (Eigen::Index i = 0; i < actions.rows(); ++i) {
      const double a = actions(i, j);
      if (!std::isfinite(a)) continue;
      const double excess = std::max(a - bounds.high[i], bounds.low[i] - a);
      if (excess > worst) worst = excess, worst_col = j, worst_row = i;
    }
  std::string detail =
      msg("largest excess beyond the control range over ", actions.cols(), " pool states");
  if (worst_col >= 0)
    detail +=
        msg("; state ", worst_col, ", action[", worst_row, "] = ", actions(worst_row, worst_col),
            " outside [", bounds.low[worst_row], ", ", bounds.high[worst_row], "]");
  return check(kCheckActionsInBounds, 0, worst, worst <= 0, detail);
}

ValidationCheck checkRolloutsFinite(const std::vector<world::RolloutEpisode>& rollouts) {
  int bad = 0;
  std::string first;
  for (std::size_t e = 0; e < rollouts.size(); ++e)
    if (rollouts[e].non_finite && bad++ == 0)
      first = msg("; first: episode ", e, ", ", rollouts[e].non_finite_detail);
  return check(kCheckRolloutsFinite, 0, bad, bad == 0,
               msg(bad, " of ", rollouts.size(), " episodes met a non-finite number", first));
}

ValidationCheck checkTerminationRate(const std::vector<world::RolloutEpisode>& rollouts,
                                     double max_rate) {
  if (rollouts.empty()) return check(kCheckTerminationRate, max_rate, kNaN, false, "no rollouts");
  int fell = 0;
  long steps = 0;
  for (const world::RolloutEpisode& ep : rollouts) {
    fell += ep.terminated;
    steps += ep.length();
  }
  const double rate = static_cast<double>(fell) / rollouts.size();
  return check(kCheckTerminationRate, max_rate, rate, rate <= max_rate,
               msg(fell, " of ", rollouts.size(), " episodes fell (health rule); mean length ",
                   number(static_cast<double>(steps) / rollouts.size()), " of ",
                   rollouts.front().max_steps, " steps"));
}

ValidationCheck checkRewardMargin(double own_per_step, long own_steps, double pool_per_step,
                                  double margin, const std::string& pool_breakdown) {
  const double value = own_per_step - pool_per_step;
  const bool passed = std::isfinite(value) && value >= margin;
  std::string detail = own_steps > 0 ? msg("learned reward per step: ", number(own_per_step),
                                           " on its own rollouts (", own_steps, " steps) vs ",
                                           number(pool_per_step), " over the pool")
                                     : std::string("no rollout step to score");
  if (!pool_breakdown.empty()) detail += "; " + pool_breakdown;
  return check(kCheckRewardMargin, margin, std::isfinite(value) ? value : kNaN, passed, detail);
}

ValidationCheck checkHeldOutAccuracy(const learning::HeldOutAccuracy& heldout,
                                     double min_accuracy) {
  if (heldout.counted <= 0)
    return check(kCheckHeldOutAccuracy, min_accuracy, kNaN, false,
                 "no held-out label of its users with value 0 or 1 to score");
  return check(kCheckHeldOutAccuracy, min_accuracy, heldout.accuracy,
               heldout.accuracy >= min_accuracy,
               msg(heldout.correct, " of ", heldout.counted, " held-out labels predicted"));
}

const ValidationCheck* ClusterGateResult::firstFailed() const {
  for (const ValidationCheck& c : validation.checks)
    if (!c.passed) return &c;
  return nullptr;
}

std::vector<int> GateResult::emptyClusters() const {
  std::vector<int> out;
  for (const ClusterGateResult& c : clusters)
    if (c.empty) out.push_back(c.index);
  return out;
}

GateResult runGate(const GateConfig& config, const std::string& env, const PoolTransitions& pool,
                   const std::vector<GateCluster>& clusters) {
  const world::ActionBounds bounds = world::actionBounds(env);
  if (pool.states.cols() == 0 || pool.states.cols() != pool.actions.cols())
    throw Error(msg("gate: pool: ", pool.states.cols(), " states and ", pool.actions.cols(),
                    " actions; need the same number, at least one"));
  GateResult result;
  result.env = env;
  result.passed = true;
  std::vector<Eigen::MatrixXf> actions(clusters.size());
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    result.clusters.push_back(gateCluster(config, env, pool, bounds, clusters[i], actions[i]));
    const ClusterGateResult& r = result.clusters.back();
    if (!r.empty && !r.validation.passed) result.passed = false;
  }
  const auto k = static_cast<Eigen::Index>(clusters.size());
  result.action_distance = Eigen::MatrixXd::Constant(k, k, kNaN);
  result.pool_action_distance = Eigen::VectorXd::Constant(k, kNaN);
  for (Eigen::Index i = 0; i < k; ++i) {
    if (actions[i].size() == 0) continue;
    result.pool_action_distance[i] = meanAbsActionDistance(actions[i], pool.actions);
    for (Eigen::Index j = 0; j <= i; ++j)
      if (actions[j].size() != 0)
        result.action_distance(i, j) = result.action_distance(j, i) =
            meanAbsActionDistance(actions[i], actions[j]);
  }
  return result;
}

double meanAbsActionDistance(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols() || a.size() == 0)
    throw Error(msg("action distance: ", a.rows(), "x", a.cols(), " against ", b.rows(), "x",
                    b.cols(), "; need the same non-empty shape"));
  return (a - b).cast<double>().cwiseAbs().mean();
}

std::string validationReport(const GateConfig& config, const GateResult& result,
                             const std::vector<WelfareRow>& welfare) {
  std::ostringstream md;
  md << "# Validation report\n\n";
  md << "- env: " << result.env << "\n";
  md << "- verdict: **" << (result.passed ? "PASS" : "FAIL")
     << "** (every cluster that serves users must pass every check; with deploy.failed_clusters: "
        "withhold, a cluster that fails is left out of the bundle and its users are not served)\n";
  const std::vector<int> empty = result.emptyClusters();
  if (!empty.empty()) {
    md << "- empty clusters (no users after EM):";
    for (int k : empty) md << " " << k;
    md << "\n";
  }
  md << "- rollouts: " << config.rollout_episodes << " episodes of up to "
     << config.rollout_max_steps << " steps, seed " << config.rollout_seed << "\n";
  md << "- held-out share of each user's labels: " << number(config.heldout_share) << "\n";
  md << "- a check passes when its value is at most its threshold (non-finite counts, excess "
        "beyond the control range, termination rate) or at least it (reward margin, held-out "
        "accuracy); n/a = could not be computed, a failure\n\n";

  for (const ClusterGateResult& c : result.clusters) {
    const char* verdict = c.validation.checks.empty() ? "not validated"
                          : c.validation.passed       ? "PASS"
                                                      : "FAIL";
    md << "## Cluster " << c.index << ": " << verdict << (c.empty ? " (empty)" : "") << "\n\n";
    md << "Users (" << c.users.size() << "): " << joinUsers(c.users) << "\n\n";
    if (c.validation.checks.empty()) {
      md << "No policy was evaluated.\n\n";
      continue;
    }
    md << "| check | threshold | value | verdict | detail |\n";
    md << "|---|---|---|---|---|\n";
    for (const ValidationCheck& v : c.validation.checks)
      md << "| " << v.name << " | " << number(v.threshold) << " | " << number(v.value) << " | "
         << (v.passed ? "pass" : "FAIL") << " | " << cell(v.detail) << " |\n";
    md << "\n";
  }

  md << actionDistanceTable(result);
  if (!welfare.empty()) {
    md << "## Welfare\n\n";
    md << "| method | utilitarian | egalitarian | Nash |\n";
    md << "|---|---|---|---|\n";
    for (const WelfareRow& w : welfare)
      md << "| " << cell(w.method) << " | " << number(w.utilitarian) << " | "
         << number(w.egalitarian) << " | " << number(w.nash) << " |\n";
    md << "\n";
  }
  return md.str();
}

void writeValidationReport(const std::string& path, const GateConfig& config,
                           const GateResult& result, const std::vector<WelfareRow>& welfare) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Error(msg("validation report: cannot open '", path, "' for writing"));
  out << validationReport(config, result, welfare);
  out.close();
  if (!out) throw Error(msg("validation report: writing '", path, "' failed"));
}

}  // namespace prec::deploy
