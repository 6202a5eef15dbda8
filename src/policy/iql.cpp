#include "policy/iql.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "data/pool.h"
#include "nn/blas.h"
#include "util/error.h"

namespace prec::policy {

namespace {

// Independent random streams of one IQL run (nn::deriveSeed(seed, stream)).
constexpr std::uint64_t kStreamValue = 0x1A1;
constexpr std::uint64_t kStreamQ1 = 0x1A2;
constexpr std::uint64_t kStreamQ2 = 0x1A3;
constexpr std::uint64_t kStreamActor = 0x1A4;
constexpr std::uint64_t kStreamBatch = 0x1A5;

constexpr double kLogSqrt2Pi = 0.91893853320467274178;  // log(sqrt(2 pi))
constexpr double kPi = 3.14159265358979323846;

template <typename T>
void requireAbove(const char* key, T value, T bound) {
  if (!(value > bound)) throw Error(msg("iql.", key, ": value ", value, " is not > ", bound));
}
void requireIn(const char* key, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi))
    throw Error(msg("iql.", key, ": value ", value, " is not in [", lo, ", ", hi, "]"));
}

nn::MlpConfig netShape(int in, const std::vector<int>& hidden, int out) {
  nn::MlpConfig c;
  c.sizes.push_back(in);
  c.sizes.insert(c.sizes.end(), hidden.begin(), hidden.end());
  c.sizes.push_back(out);
  return c;
}

// The reward_scaling modes (docs/iql.md, "Design choices").
void requireRewardScaling(const std::string& mode) {
  for (const char* known : {"return_range", "nonnegative_return_range", "standardize", "none"})
    if (mode == known) return;
  throw Error(msg("iql.reward_scaling: value '", mode,
                  "' is not one of return_range, nonnegative_return_range, standardize, none"));
}

nn::AdamWConfig adamConfig(double lr) {
  nn::AdamWConfig c;  // Adam: AdamW without weight decay
  c.lr = lr;
  c.weightDecay = 0.0;
  return c;
}

// An unbiased-enough index in [0, n): the high half of a 128-bit product (bias < n / 2^64).
nn::Index drawIndex(nn::SplitMix64& rng, nn::Index n) {
  const unsigned __int128 wide = static_cast<unsigned __int128>(rng.next()) * std::uint64_t(n);
  return nn::Index(wide >> 64);
}

// FLOPs of training one net on n samples: forward W X, backward dW and dX (no first-layer dX).
double trainFlops(const nn::Mlp& net, double n) {
  const double macs = double(net.macsPerSample());
  const double first = double(net.config().sizes[0]) * net.config().sizes[1];
  return n * (6.0 * macs - 2.0 * first);
}

}  // namespace

// ---- config ----

void IqlConfig::validate() const {
  requireAbove("steps", steps, 0L);
  requireAbove("batch", batch, 0);
  requireAbove("lr", lr, 0.0);
  requireIn("gamma", gamma, 0.0, 1.0);
  if (!(expectile > 0.0 && expectile < 1.0))
    throw Error(msg("iql.expectile: value ", expectile, " is not in (0, 1)"));
  requireAbove("temperature", temperature, 0.0);
  requireAbove("weight_clip", weight_clip, 0.0);
  requireIn("polyak", polyak, 0.0, 1.0);
  if (hidden.empty()) throw Error("iql.hidden: value [] needs at least one width");
  for (std::size_t i = 0; i < hidden.size(); ++i)
    if (hidden[i] <= 0) throw Error(msg("iql.hidden[", i, "]: value ", hidden[i], " is not > 0"));
  if (checkpoint_every < 0)
    throw Error(msg("iql.checkpoint_every: value ", checkpoint_every, " is not >= 0"));
  if (actor_lr_schedule != "cosine" && actor_lr_schedule != "constant")
    throw Error(msg("iql.actor_lr_schedule: value '", actor_lr_schedule,
                    "' is not one of cosine, constant"));
  requireRewardScaling(reward_scaling);
  if (!(log_std_min < log_std_max) || !std::isfinite(log_std_min) || !std::isfinite(log_std_max))
    throw Error(msg("iql.log_std_min / log_std_max: values ", log_std_min, " / ", log_std_max,
                    " are not finite with min < max"));
}

IqlConfig iqlConfigFrom(const ConfigSection& section) {
  IqlConfig c;
  c.steps = section.get<long>("steps");
  c.batch = section.get<int>("batch");
  c.lr = section.get<double>("lr");
  c.gamma = section.get<double>("gamma");
  c.expectile = section.get<double>("expectile");
  c.temperature = section.get<double>("temperature");
  c.weight_clip = section.get<double>("weight_clip");
  c.polyak = section.get<double>("polyak");
  c.hidden = section.get<std::vector<int>>("hidden");
  c.seed = section.get<std::uint64_t>("seed");
  c.checkpoint_every = section.get<long>("checkpoint_every");
  c.actor_lr_schedule = section.get<std::string>("actor_lr_schedule");
  c.normalize_states = section.get<bool>("normalize_states");
  c.reward_scaling = section.get<std::string>("reward_scaling");
  c.log_std_min = section.get<double>("log_std_min");
  c.log_std_max = section.get<double>("log_std_max");
  section.rejectUnknown();
  try {
    c.validate();
  } catch (const Error& e) {
    throw Error(msg("config ", section.origin("steps"), ": ", e.what()));
  }
  return c;
}

// ---- dataset ----

void IqlDataset::validate() const {
  const nn::Index n = size();
  if (n < 1 || obsDim() < 1 || actDim() < 1)
    throw Error(msg("iql dataset: ", n, " transitions of obs ", obsDim(), " / act ", actDim(),
                    " (needs at least one of each)"));
  if (next_states.rows() != obsDim() || next_states.cols() != n || actions.cols() != n ||
      rewards.rows() != 1 || rewards.cols() != n || terminals.rows() != 1 || terminals.cols() != n)
    throw Error(msg("iql dataset: states ", obsDim(), "x", n, ", actions ", actDim(), "x",
                    actions.cols(), ", next_states ", next_states.rows(), "x", next_states.cols(),
                    ", rewards ", rewards.rows(), "x", rewards.cols(), ", terminals ",
                    terminals.rows(), "x", terminals.cols(), " do not agree"));
  const auto firstBad = [](const nn::Matrix& m) {
    for (nn::Index i = 0; i < m.size(); ++i)
      if (!std::isfinite(m.data()[i])) return i;
    return nn::Index(-1);
  };
  for (const auto& [name, m] : {std::pair<const char*, const nn::Matrix*>{"states", &states},
                                {"actions", &actions},
                                {"rewards", &rewards},
                                {"next_states", &next_states}}) {
    const nn::Index bad = firstBad(*m);
    if (bad >= 0)
      throw Error(
          msg("iql dataset: ", name, " of transition ", bad / m->rows(), " is ", m->data()[bad]));
  }
  for (nn::Index i = 0; i < actions.size(); ++i)
    if (std::abs(actions.data()[i]) > 1.0f + 1e-5f)
      throw Error(msg("iql dataset: action of transition ", i / actDim(), " is ", actions.data()[i],
                      ", outside [-1, 1]"));
  for (nn::Index i = 0; i < n; ++i)
    if (terminals(0, i) != 0.0f && terminals(0, i) != 1.0f)
      throw Error(
          msg("iql dataset: terminal of transition ", i, " is ", terminals(0, i), ", not 0 or 1"));
  if (episode_starts.size() != episode_lengths.size())
    throw Error(msg("iql dataset: ", episode_starts.size(), " episode starts but ",
                    episode_lengths.size(), " lengths"));
  std::int64_t next = 0;
  for (std::size_t e = 0; e < episode_starts.size(); ++e) {
    if (episode_starts[e] != next || episode_lengths[e] < 1)
      throw Error(msg("iql dataset: episode ", e, " starts at ", episode_starts[e], " with length ",
                      episode_lengths[e], " (expected a start at ", next, ", length >= 1)"));
    next += episode_lengths[e];
  }
  if (!episode_starts.empty() && next != n)
    throw Error(msg("iql dataset: episodes cover ", next, " transitions, the data has ", n));
}

IqlDataset iqlDatasetFrom(const data::Pool& pool, const std::vector<float>& rewards) {
  const nn::Index n = nn::Index(pool.size());
  if (rewards.size() != pool.size())
    throw Error(msg("iql dataset: ", rewards.size(), " rewards for a pool of ", pool.size(),
                    " transitions"));
  using CMap = Eigen::Map<const nn::Matrix>;
  IqlDataset d;
  // The pool is row-major N x dim: as a column-major dim x N matrix it is one column per sample.
  d.states = CMap(pool.observations.data(), pool.obs_dim, n);
  d.actions = CMap(pool.actions.data(), pool.act_dim, n);
  d.next_states = CMap(pool.next_observations.data(), pool.obs_dim, n);
  d.rewards = CMap(rewards.data(), 1, n);
  d.terminals.resize(1, n);
  for (nn::Index i = 0; i < n; ++i) d.terminals(0, i) = pool.terminals[i] != 0 ? 1.0f : 0.0f;
  for (const data::Episode& e : pool.episodes) {
    d.episode_starts.push_back(e.start);
    d.episode_lengths.push_back(e.length);
  }
  d.validate();
  return d;
}

RewardScale rewardScaleOf(const IqlDataset& data, const std::string& mode) {
  if (mode == "none") return {};
  if (mode == "return_range" || mode == "nonnegative_return_range") {
    if (data.episode_starts.empty())
      throw Error(msg("iql reward_scaling: ", mode, " needs the dataset's episodes (it has none)"));
    // nonnegative_return_range first shifts every reward by -min, so no step is worth less
    // than ending the episode; the returns are then those of the shifted rewards.
    const double shift =
        mode == "return_range" ? 0.0 : -static_cast<double>(data.rewards.minCoeff());
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t e = 0; e < data.episode_starts.size(); ++e) {
      double ret = 0;
      for (std::int64_t i = 0; i < data.episode_lengths[e]; ++i)
        ret += data.rewards(0, data.episode_starts[e] + i) + shift;
      lo = std::min(lo, ret);
      hi = std::max(hi, ret);
    }
    if (!(hi - lo > 1e-9))
      throw Error(msg("iql reward_scaling: ", mode, ": episode returns span [", lo, ", ", hi,
                      "], nothing to scale by (use standardize or none)"));
    const double scale = 1000.0 / (hi - lo);
    return {scale, shift * scale};
  }
  if (mode == "standardize") {
    const double mean = data.rewards.cast<double>().mean();
    const double var = (data.rewards.cast<double>().array() - mean).square().mean();
    if (!(var > 1e-18))
      throw Error(
          msg("iql reward_scaling: standardize: rewards have variance ", var, " (use none)"));
    const double inv = 1.0 / std::sqrt(var);
    return {inv, -mean * inv};
  }
  requireRewardScaling(mode);
  return {};  // not reached: requireRewardScaling threw
}

// ---- losses ----

template <typename S>
double expectileLoss(const nn::ConstRefT<S>& target, const nn::ConstRefT<S>& v, double tau,
                     nn::RefT<S> dv) {
  const nn::Index n = v.size();
  double loss = 0;
  const S scale = S(2.0 / double(n));
  for (nn::Index j = 0; j < n; ++j) {
    const S u = target(0, j) - v(0, j);
    const S w = u < S(0) ? S(1.0 - tau) : S(tau);
    loss += double(w * u * u);
    dv(0, j) = -scale * w * u;
  }
  return loss / double(n);
}

template <typename S>
double twinQLoss(const nn::ConstRefT<S>& q1, const nn::ConstRefT<S>& q2, const nn::ConstRefT<S>& y,
                 nn::RefT<S> dq1, nn::RefT<S> dq2) {
  const nn::Index n = y.size();
  double loss = 0;
  const S scale = S(1.0 / double(n));
  for (nn::Index j = 0; j < n; ++j) {
    const S e1 = q1(0, j) - y(0, j), e2 = q2(0, j) - y(0, j);
    loss += double(e1 * e1 + e2 * e2);
    dq1(0, j) = scale * e1;
    dq2(0, j) = scale * e2;
  }
  return loss / (2.0 * double(n));
}

namespace {
// The pre-tanh value of a dataset action, atanh of the action clipped to +-(1 - eps).
template <typename S>
S preTanh(S a, S& clipped) {
  const S lim = S(1.0 - kActionEps);
  clipped = std::clamp(a, -lim, lim);
  return std::atanh(clipped);
}
}  // namespace

template <typename S>
void tanhGaussianLogProb(const nn::ConstRefT<S>& out, const nn::ConstRefT<S>& actions,
                         double logStdMin, double logStdMax, nn::RefT<S> logp) {
  const nn::Index act = actions.rows(), n = actions.cols();
  for (nn::Index j = 0; j < n; ++j) {
    double sum = 0;
    for (nn::Index i = 0; i < act; ++i) {
      S a;
      const S x = preTanh(actions(i, j), a);
      const S logStd = std::clamp(out(act + i, j), S(logStdMin), S(logStdMax));
      const S z = (x - out(i, j)) * std::exp(-logStd);
      // Gaussian density of x, times |dx/da| = 1 / (1 - a^2).
      sum += double(-S(0.5) * z * z - logStd - S(kLogSqrt2Pi) - std::log1p(-a * a));
    }
    logp(0, j) = S(sum);
  }
}

template <typename S>
double awrLoss(const nn::ConstRefT<S>& out, const nn::ConstRefT<S>& actions,
               const nn::ConstRefT<S>& weights, double logStdMin, double logStdMax,
               nn::RefT<S> dOut) {
  const nn::Index act = actions.rows(), n = actions.cols();
  const S lo = S(logStdMin), hi = S(logStdMax);
  double loss = 0;
  for (nn::Index j = 0; j < n; ++j) {
    const S w = weights(0, j);
    const S g = w / S(n);  // dL/dlogp_j = -w_j / n
    double logp = 0;
    for (nn::Index i = 0; i < act; ++i) {
      S a;
      const S x = preTanh(actions(i, j), a);
      const S rawLogStd = out(act + i, j);
      const S logStd = std::clamp(rawLogStd, lo, hi);
      const S invStd = std::exp(-logStd);
      const S z = (x - out(i, j)) * invStd;
      logp += double(-S(0.5) * z * z - logStd - S(kLogSqrt2Pi) - std::log1p(-a * a));
      dOut(i, j) = -g * z * invStd;  // dlogp/dmu = z / std
      // dlogp/dlogstd = z^2 - 1 inside the clamp, 0 where the clamp holds it.
      dOut(act + i, j) = (rawLogStd >= lo && rawLogStd <= hi) ? -g * (z * z - S(1)) : S(0);
    }
    loss -= double(w) * logp;
  }
  return loss / double(n);
}

#define PREC_IQL_INSTANTIATE(S)                                                                  \
  template double expectileLoss<S>(const nn::ConstRefT<S>&, const nn::ConstRefT<S>&, double,     \
                                   nn::RefT<S>);                                                 \
  template double twinQLoss<S>(const nn::ConstRefT<S>&, const nn::ConstRefT<S>&,                 \
                               const nn::ConstRefT<S>&, nn::RefT<S>, nn::RefT<S>);               \
  template void tanhGaussianLogProb<S>(const nn::ConstRefT<S>&, const nn::ConstRefT<S>&, double, \
                                       double, nn::RefT<S>);                                     \
  template double awrLoss<S>(const nn::ConstRefT<S>&, const nn::ConstRefT<S>&,                   \
                             const nn::ConstRefT<S>&, double, double, nn::RefT<S>);
PREC_IQL_INSTANTIATE(float)
PREC_IQL_INSTANTIATE(double)
#undef PREC_IQL_INSTANTIATE

// ---- trainer ----

IqlTrainer::IqlTrainer(const IqlDataset& data, const IqlConfig& config) : config_(config) {
  config_.validate();
  data.validate();
  nn::warmBlas();
  obs_dim_ = data.obsDim();
  act_dim_ = data.actDim();
  size_ = data.size();

  state_mean_ = nn::Vector::Zero(obs_dim_);
  state_inv_std_ = nn::Vector::Ones(obs_dim_);
  if (config_.normalize_states) {
    const Eigen::MatrixXd s = data.states.cast<double>();
    const Eigen::VectorXd mean = s.rowwise().mean();
    const Eigen::VectorXd var = (s.colwise() - mean).array().square().rowwise().mean();
    state_mean_ = mean.cast<float>();
    state_inv_std_ = (1.0 / var.array().sqrt().max(kStateStdFloor)).matrix().cast<float>();
  }
  const auto normalise = [&](const nn::Matrix& m) -> nn::Matrix {
    return ((m.colwise() - state_mean_).array().colwise() * state_inv_std_.array()).matrix();
  };
  states_ = normalise(data.states);
  next_states_ = normalise(data.next_states);
  actions_ = data.actions;
  reward_scale_ = rewardScaleOf(data, config_.reward_scaling);
  rewards_ = ((data.rewards.transpose().cast<double>().array() * reward_scale_.scale) +
              reward_scale_.shift)
                 .matrix()
                 .cast<float>();
  masks_ = (1.0f - data.terminals.transpose().array()).matrix();

  const std::uint64_t seed = config_.seed;
  value_ = nn::Mlp(netShape(obs_dim_, config_.hidden, 1), nn::deriveSeed(seed, kStreamValue));
  q1_ = nn::Mlp(netShape(obs_dim_ + act_dim_, config_.hidden, 1), nn::deriveSeed(seed, kStreamQ1));
  q2_ = nn::Mlp(netShape(obs_dim_ + act_dim_, config_.hidden, 1), nn::deriveSeed(seed, kStreamQ2));
  actor_ =
      nn::Mlp(netShape(obs_dim_, config_.hidden, 2 * act_dim_), nn::deriveSeed(seed, kStreamActor));
  q1_target_ = q1_;
  q2_target_ = q2_;
  value_opt_ = nn::AdamW(adamConfig(config_.lr), value_.numParams());
  q1_opt_ = nn::AdamW(adamConfig(config_.lr), q1_.numParams());
  q2_opt_ = nn::AdamW(adamConfig(config_.lr), q2_.numParams());
  actor_opt_ = nn::AdamW(adamConfig(config_.lr), actor_.numParams());
  batch_rng_.seed(nn::deriveSeed(seed, kStreamBatch));

  const nn::Index b = config_.batch;
  value_.reserve(b);
  for (nn::Mlp* net : {&q1_, &q2_, &q1_target_, &q2_target_, &actor_}) net->reserve(b);
  batch_index_.resize(std::size_t(b));
  sa_.setZero(obs_dim_ + act_dim_, b);
  v_in_.setZero(obs_dim_, 2 * b);
  actions_b_.setZero(act_dim_, b);
  for (nn::Matrix* m :
       {&rewards_b_, &masks_b_, &target_q_, &next_v_, &u_, &dv_, &y_, &dq1_, &dq2_, &weights_})
    m->setZero(1, b);
  dactor_.setZero(2 * act_dim_, b);
}

void IqlTrainer::sampleBatch() {
  const nn::Index b = config_.batch;
  for (nn::Index j = 0; j < b; ++j) {
    const nn::Index i = drawIndex(batch_rng_, size_);
    batch_index_[std::size_t(j)] = i;
    sa_.col(j).head(obs_dim_) = states_.col(i);
    sa_.col(j).tail(act_dim_) = actions_.col(i);
    v_in_.col(j) = states_.col(i);
    v_in_.col(b + j) = next_states_.col(i);
    actions_b_.col(j) = actions_.col(i);
    rewards_b_(0, j) = rewards_[i];
    masks_b_(0, j) = masks_[i];
  }
}

// L_V = mean(|tau - 1(u < 0)| u^2), u = min(Q1_targ, Q2_targ)(s, a) - V(s). V(s') for the Q
// target comes from the same (pre-update) V.
void IqlTrainer::updateValue() {
  const nn::Index b = config_.batch;
  target_q_ = q1_target_.forwardNoCopy(sa_, false);
  target_q_ = target_q_.cwiseMin(q2_target_.forwardNoCopy(sa_, false));
  next_v_ = value_.forwardNoCopy(v_in_.rightCols(b), false);
  const nn::ConstRef v = value_.forwardNoCopy(v_in_.leftCols(b), true);
  u_ = target_q_ - v;
  losses_.mean_v = double(v.mean());
  losses_.value = expectileLoss<float>(target_q_, v, config_.expectile, dv_);
  value_.backward(dv_);
  value_opt_.step(value_);
}

// y = r + gamma (1 - terminal) V(s'); L_Q = (mse(Q1, y) + mse(Q2, y)) / 2; then Polyak.
void IqlTrainer::updateQ() {
  y_ = (rewards_b_.array() + float(config_.gamma) * masks_b_.array() * next_v_.array()).matrix();
  const nn::ConstRef q1 = q1_.forwardNoCopy(sa_, true);
  const nn::ConstRef q2 = q2_.forwardNoCopy(sa_, true);
  losses_.q = twinQLoss<float>(q1, q2, y_, dq1_, dq2_);
  q1_.backward(dq1_);
  q2_.backward(dq2_);
  q1_opt_.step(q1_);
  q2_opt_.step(q2_);
  const float p = float(config_.polyak);
  q1_target_.params() = (1.0f - p) * q1_target_.params() + p * q1_.params();
  q2_target_.params() = (1.0f - p) * q2_target_.params() + p * q2_.params();
}

// L_pi = -mean(min(exp(beta u), weight_clip) log pi(a | s)), with u from the value step.
void IqlTrainer::updateActor() {
  const nn::Index b = config_.batch;
  const float beta = float(config_.temperature), clip = float(config_.weight_clip);
  weights_ = (beta * u_.array()).exp().min(clip).matrix();
  losses_.mean_weight = double(weights_.mean());
  const nn::ConstRef out = actor_.forwardNoCopy(v_in_.leftCols(b), true);
  losses_.actor =
      awrLoss<float>(out, actions_b_, weights_, config_.log_std_min, config_.log_std_max, dactor_);
  actor_.backward(dactor_);
  losses_.actor_lr = actorLr();
  actor_opt_.config().lr = losses_.actor_lr;
  actor_opt_.step(actor_);
}

double IqlTrainer::actorLr() const {
  if (config_.actor_lr_schedule == "constant") return config_.lr;
  const double t = double(std::min(steps_done_, config_.steps)) / double(config_.steps);
  return config_.lr * 0.5 * (1.0 + std::cos(kPi * t));
}

void IqlTrainer::step() {
  sampleBatch();
  updateValue();
  updateQ();
  updateActor();
  ++steps_done_;
}

void IqlTrainer::runSteps(long n, const std::function<void(long, const IqlLosses&)>& onProgress) {
  for (long i = 0; i < n; ++i) {
    step();
    if (onProgress) onProgress(steps_done_, losses_);
  }
}

double IqlTrainer::flopsPerStep() const {
  const double b = double(config_.batch);
  const double forwardQ = 2.0 * double(q1_.macsPerSample()) * b;
  return 2.0 * forwardQ                              // targets
         + 2.0 * double(value_.macsPerSample()) * b  // V(s')
         + trainFlops(value_, b)                     // V(s)
         + 2.0 * trainFlops(q1_, b) + trainFlops(actor_, b);
}

Policy IqlTrainer::policy() const {
  return Policy(actor_, state_mean_, state_inv_std_);
}

// ---- checkpoint ----

namespace {
constexpr const char* kCheckpointKind = "prec_iql_checkpoint";

// What a checkpoint must agree on with the trainer that loads it, field by field.
std::vector<std::pair<std::string, double>> shapeFields(const IqlConfig& c, int obs, int act,
                                                        nn::Index n, const RewardScale& scale) {
  std::vector<std::pair<std::string, double>> f = {
      {"obs_dim", obs},
      {"act_dim", act},
      {"transitions", double(n)},
      {"steps", double(c.steps)},
      {"batch", c.batch},
      {"lr", c.lr},
      {"gamma", c.gamma},
      {"expectile", c.expectile},
      {"temperature", c.temperature},
      {"weight_clip", c.weight_clip},
      {"polyak", c.polyak},
      {"seed", double(c.seed)},
      {"actor_lr_schedule", c.actor_lr_schedule == "cosine" ? 1.0 : 0.0},
      {"normalize_states", c.normalize_states ? 1.0 : 0.0},
      {"log_std_min", c.log_std_min},
      {"log_std_max", c.log_std_max},
      {"reward_scale", scale.scale},
      {"reward_shift", scale.shift},
      {"hidden layers", double(c.hidden.size())}};
  for (std::size_t i = 0; i < c.hidden.size(); ++i)
    f.emplace_back(msg("hidden[", i, "]"), c.hidden[i]);
  return f;
}

void writeParams(nn::ByteWriter& out, const nn::Mlp& net) {
  out.pod<std::uint64_t>(std::uint64_t(net.numParams()));
  out.raw(net.params().data(), sizeof(float) * net.params().size());
}
void readParams(nn::ByteReader& in, nn::Mlp& net, const char* what) {
  const auto n = in.pod<std::uint64_t>(what);
  if (n != std::uint64_t(net.numParams()))
    throw Error(msg(in.source(), ": ", what, " has ", n, " parameters, the trainer's net ",
                    net.numParams()));
  in.raw(net.params().data(), sizeof(float) * net.params().size(), what);
}
}  // namespace

void IqlTrainer::saveCheckpoint(const std::string& path) const {
  nn::ByteWriter out;
  const auto fields = shapeFields(config_, obs_dim_, act_dim_, size_, reward_scale_);
  out.pod<std::uint32_t>(std::uint32_t(fields.size()));
  for (const auto& [name, value] : fields) {
    out.str(name);
    out.pod<double>(value);
  }
  out.pod<std::int64_t>(steps_done_);
  out.pod<std::uint64_t>(batch_rng_.state());
  writeParams(out, value_);
  writeParams(out, q1_);
  writeParams(out, q2_);
  writeParams(out, q1_target_);
  writeParams(out, q2_target_);
  writeParams(out, actor_);
  value_opt_.writeState(out);
  q1_opt_.writeState(out);
  q2_opt_.writeState(out);
  actor_opt_.writeState(out);
  nn::saveFile(path, kCheckpointKind, out);
}

void IqlTrainer::loadCheckpoint(const std::string& path) {
  nn::ByteReader in = nn::loadFile(path, kCheckpointKind);
  const auto expected = shapeFields(config_, obs_dim_, act_dim_, size_, reward_scale_);
  const auto count = in.pod<std::uint32_t>("checkpoint field count");
  if (count != expected.size())
    throw Error(msg(path, ": checkpoint has ", count, " config fields, this trainer ",
                    expected.size(), " (hidden layers or format differ)"));
  for (const auto& [name, value] : expected) {
    const std::string got = in.str("checkpoint field name");
    const double v = in.pod<double>("checkpoint field value");
    if (got != name || v != value)
      throw Error(
          msg(path, ": checkpoint ", got, " = ", v, ", this trainer has ", name, " = ", value));
  }
  // Read into copies, so a bad file leaves this trainer as it was.
  const auto steps = in.pod<std::int64_t>("step count");
  const auto rngState = in.pod<std::uint64_t>("minibatch rng state");
  nn::Mlp* nets[] = {&value_, &q1_, &q2_, &q1_target_, &q2_target_, &actor_};
  const char* names[] = {"value net",     "q1 net",        "q2 net",
                         "q1 target net", "q2 target net", "actor net"};
  std::vector<nn::Mlp> read;
  for (int i = 0; i < 6; ++i) {
    read.push_back(*nets[i]);
    readParams(in, read.back(), names[i]);
  }
  nn::AdamW* opts[] = {&value_opt_, &q1_opt_, &q2_opt_, &actor_opt_};
  std::vector<nn::AdamW> readOpts;
  for (nn::AdamW* opt : opts) {
    readOpts.push_back(*opt);
    readOpts.back().readState(in);
  }
  in.expectEnd();
  if (steps < 0) throw Error(msg(path, ": checkpoint step count ", steps, " is negative"));
  for (int i = 0; i < 6; ++i) nets[i]->params() = read[std::size_t(i)].params();
  for (int i = 0; i < 4; ++i) *opts[i] = readOpts[std::size_t(i)];
  steps_done_ = steps;
  batch_rng_.seed(rngState);
}

}  // namespace prec::policy
