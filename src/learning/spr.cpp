#include "learning/spr.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "data/pool.h"
#include "nn/losses.h"
#include "nn/rng.h"
#include "util/config.h"
#include "util/error.h"

namespace prec::learning {

namespace {
constexpr double kMinStd = 1e-6;

// Per-row mean and 1/std of a dim x N matrix (std below kMinStd: only centred).
void rowStats(const nn::ConstRef& m, nn::Vector& mean, nn::Vector& invStd) {
  const Eigen::VectorXd mu = m.cast<double>().rowwise().mean();
  const Eigen::VectorXd var =
      (m.cast<double>().colwise() - mu).array().square().rowwise().mean().matrix();
  mean = mu.cast<float>();
  invStd.resize(mu.size());
  for (nn::Index i = 0; i < mu.size(); ++i) {
    const double sd = std::sqrt(var[i]);
    invStd[i] = sd < kMinStd ? 1.0f : float(1.0 / sd);
  }
}

nn::MlpConfig encoderShape(const SprConfig& c, int inDim) {
  nn::MlpConfig m;
  m.sizes.push_back(inDim);
  for (int h : c.hidden) m.sizes.push_back(h);
  m.sizes.push_back(c.latent);
  m.dropout = c.dropout;
  return m;
}
}  // namespace

void SprConfig::validate() const {
  if (hidden.empty()) throw Error("spr.hidden: empty, need at least one hidden layer");
  for (std::size_t i = 0; i < hidden.size(); ++i)
    if (hidden[i] <= 0) throw Error(msg("spr.hidden[", i, "]: value ", hidden[i], " is not > 0"));
  if (latent <= 0) throw Error(msg("spr.latent: value ", latent, " is not > 0"));
  if (!(dropout >= 0 && dropout < 1))
    throw Error(msg("spr.dropout: value ", dropout, " not in [0, 1)"));
  if (!(lr > 0)) throw Error(msg("spr.lr: value ", lr, " is not > 0"));
  if (!(weight_decay >= 0)) throw Error(msg("spr.weight_decay: value ", weight_decay, " is < 0"));
  if (batch <= 0) throw Error(msg("spr.batch: value ", batch, " is not > 0"));
  if (epochs < 0) throw Error(msg("spr.epochs: value ", epochs, " is < 0"));
  if (predictor_hidden <= 0)
    throw Error(msg("spr.predictor_hidden: value ", predictor_hidden, " is not > 0"));
}

SprConfig sprConfigFrom(const ConfigSection& section) {
  SprConfig c;
  c.hidden = section.get<std::vector<int>>("hidden");
  c.latent = section.get<int>("latent");
  c.dropout = section.get<double>("dropout");
  c.predictor_hidden = section.get<int>("predictor_hidden");
  c.lr = section.get<double>("lr");
  c.weight_decay = section.get<double>("weight_decay");
  c.batch = section.get<int>("batch");
  c.epochs = section.get<int>("epochs");
  c.seed = section.get<std::uint64_t>("seed");
  section.rejectUnknown();
  c.validate();
  return c;
}

SprTransitions poolTransitions(const data::Pool& pool) {
  const nn::Index n = static_cast<nn::Index>(pool.size());
  if (pool.next_observations.size() != pool.observations.size())
    throw Error(msg("pool next_observations: ", pool.next_observations.size(),
                    " values, observations has ", pool.observations.size()));
  using CMap = Eigen::Map<const nn::Matrix>;
  return {CMap(pool.observations.data(), pool.obs_dim, n),
          CMap(pool.actions.data(), pool.act_dim, n),
          CMap(pool.next_observations.data(), pool.obs_dim, n)};
}

// ---- Encoder ----

Encoder::Encoder(nn::Mlp net, nn::Vector inputMean, nn::Vector inputInvStd, int obsDim, int actDim)
    : net_(std::move(net)),
      mean_(std::move(inputMean)),
      invStd_(std::move(inputInvStd)),
      obsDim_(obsDim),
      actDim_(actDim) {
  if (net_.inputDim() != obsDim + actDim || mean_.size() != net_.inputDim() ||
      invStd_.size() != net_.inputDim())
    throw Error(msg("spr encoder: input ", net_.inputDim(), " != obs ", obsDim, " + act ", actDim,
                    " (or statistics of size ", mean_.size(), ")"));
}

void Encoder::encode(const nn::ConstRef& states, const nn::ConstRef& actions, nn::Ref out) {
  const nn::Index n = states.cols();
  if (states.rows() != obsDim_ || actions.rows() != actDim_ || actions.cols() != n)
    throw Error(msg("spr encode: states ", states.rows(), "x", n, " and actions ", actions.rows(),
                    "x", actions.cols(), " do not fit obs_dim ", obsDim_, ", act_dim ", actDim_));
  if (out.rows() != latentDim() || out.cols() != n)
    throw Error(msg("spr encode: output is ", out.rows(), "x", out.cols(), ", expected ",
                    latentDim(), "x", n));
  if (x_.rows() != net_.inputDim()) x_.resize(net_.inputDim(), kChunk);
  for (nn::Index k = 0; k < n; k += kChunk) {
    const nn::Index b = std::min(kChunk, n - k);
    auto x = x_.leftCols(b);
    x.topRows(obsDim_) = states.middleCols(k, b);
    x.bottomRows(actDim_) = actions.middleCols(k, b);
    x = ((x.colwise() - mean_).array().colwise() * invStd_.array()).matrix();
    out.middleCols(k, b) = net_.forward(x, false);
  }
}

nn::Matrix Encoder::encode(const nn::ConstRef& states, const nn::ConstRef& actions) {
  nn::Matrix out(latentDim(), states.cols());
  encode(states, actions, out);
  return out;
}

void Encoder::write(nn::ByteWriter& out) const {
  out.pod<std::int32_t>(obsDim_);
  out.pod<std::int32_t>(actDim_);
  out.raw(mean_.data(), sizeof(float) * mean_.size());
  out.raw(invStd_.data(), sizeof(float) * invStd_.size());
  net_.write(out);
}

Encoder Encoder::read(nn::ByteReader& in) {
  const int obs = in.pod<std::int32_t>("encoder obs_dim");
  const int act = in.pod<std::int32_t>("encoder act_dim");
  if (obs <= 0 || act <= 0 || obs + act > 100000)
    throw Error(msg(in.source(), ": encoder obs_dim ", obs, " / act_dim ", act, " out of range"));
  nn::Vector mean(obs + act), inv(obs + act);
  in.raw(mean.data(), sizeof(float) * mean.size(), "encoder input mean");
  in.raw(inv.data(), sizeof(float) * inv.size(), "encoder input 1/std");
  nn::Mlp net = nn::Mlp::read(in);
  try {
    return Encoder(std::move(net), std::move(mean), std::move(inv), obs, act);
  } catch (const Error& e) {
    throw Error(msg(in.source(), ": ", e.what()));
  }
}

void Encoder::save(const std::string& path) const {
  nn::saveObject(*this, path, "spr_encoder");
}

Encoder Encoder::load(const std::string& path) {
  return nn::loadObject<Encoder>(path, "spr_encoder");
}

// ---- Trainer ----

SprTrainer::SprTrainer(const SprTransitions& data, const SprConfig& config)
    : config_(config),
      obsDim_(static_cast<int>(data.states.rows())),
      actDim_(static_cast<int>(data.actions.rows())),
      rng_(nn::deriveSeed(config.seed, 3)) {
  config_.validate();
  const nn::Index n = data.states.cols();
  if (n == 0) throw Error("spr: the pool has 0 transitions");
  if (data.actions.cols() != n || data.nextStates.cols() != n || data.nextStates.rows() != obsDim_)
    throw Error(msg("spr: states ", obsDim_, "x", n, ", actions ", actDim_, "x",
                    data.actions.cols(), " and next states ", data.nextStates.rows(), "x",
                    data.nextStates.cols(), " do not match"));
  inputs_.resize(obsDim_ + actDim_, n);
  inputs_.topRows(obsDim_) = data.states;
  inputs_.bottomRows(actDim_) = data.actions;
  if (!inputs_.allFinite() || !data.nextStates.allFinite())
    throw Error("spr: the pool holds non-finite states, actions or next states");
  targets_ = data.nextStates - data.states;
  nn::Vector tMean, tInv;
  rowStats(inputs_, inMean_, inInvStd_);
  rowStats(targets_, tMean, tInv);
  inputs_ = ((inputs_.colwise() - inMean_).array().colwise() * inInvStd_.array()).matrix();
  targets_ = ((targets_.colwise() - tMean).array().colwise() * tInv.array()).matrix();

  encoder_ = nn::Mlp(encoderShape(config_, obsDim_ + actDim_), nn::deriveSeed(config_.seed, 1));
  predictor_ = nn::Mlp(nn::MlpConfig{{config_.latent, config_.predictor_hidden, obsDim_}, 0.0},
                       nn::deriveSeed(config_.seed, 2));
  nn::AdamWConfig opt;
  opt.lr = config_.lr;
  opt.weightDecay = config_.weight_decay;
  encoderOpt_ = nn::AdamW(opt, encoder_.numParams());
  predictorOpt_ = nn::AdamW(opt, predictor_.numParams());
  const nn::Index b = std::min<nn::Index>(config_.batch, n);
  encoder_.reserve(b);
  predictor_.reserve(b, true);
  xb_.resize(obsDim_ + actDim_, b);
  yb_.resize(obsDim_, b);
  dPred_.resize(obsDim_, b);
  order_.resize(n);
  for (nn::Index i = 0; i < n; ++i) order_[i] = i;
}

double SprTrainer::runEpoch() {
  std::shuffle(order_.begin(), order_.end(), rng_);
  const nn::Index n = size(), B = xb_.cols();
  double sum = 0;
  for (nn::Index k = 0; k < n; k += B) {
    const nn::Index b = std::min(B, n - k);
    for (nn::Index j = 0; j < b; ++j) {
      xb_.col(j) = inputs_.col(order_[k + j]);
      yb_.col(j) = targets_.col(order_[k + j]);
    }
    const nn::ConstRef z = encoder_.forward(xb_.leftCols(b), true);
    const nn::ConstRef pred = predictor_.forward(z, true);
    const double loss = nn::mseLoss<float>(pred, yb_.leftCols(b), dPred_.leftCols(b));
    const nn::ConstRef dz = predictor_.backward(dPred_.leftCols(b), true);
    encoder_.backward(dz);
    encoderOpt_.step(encoder_);
    predictorOpt_.step(predictor_);
    sum += loss * double(b);
  }
  ++epochs_;
  return sum / double(n);
}

double SprTrainer::flopsPerEpoch() const {
  // forward 2 macs, backward 2 (dW) + 2 (dX, except the encoder's first layer) per sample.
  const double first = double(encoder_.config().sizes[0]) * encoder_.config().sizes[1];
  const double macs = double(encoder_.macsPerSample() + predictor_.macsPerSample());
  return double(size()) * (6.0 * macs - 2.0 * first);
}

Encoder SprTrainer::encoder() const {
  return Encoder(encoder_, inMean_, inInvStd_, obsDim_, actDim_);
}

SprResult trainSpr(const SprTransitions& data, const SprConfig& config,
                   const std::function<void(int, double)>& onEpoch) {
  const auto start = std::chrono::steady_clock::now();
  SprTrainer trainer(data, config);
  SprResult result;
  for (int e = 0; e < config.epochs; ++e) {
    result.lossCurve.push_back(trainer.runEpoch());
    if (onEpoch) onEpoch(e, result.lossCurve.back());
  }
  result.encoder = trainer.encoder();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace prec::learning
