#include "policy/policy.h"

#include <cmath>

#include "util/error.h"

namespace prec::policy {

namespace {
constexpr const char* kPolicyKind = "prec_policy";
}  // namespace

Policy::Policy(const nn::Mlp& actor, const nn::Vector& state_mean,
               const nn::Vector& state_inv_std) {
  obs_dim_ = actor.inputDim();
  if (actor.outputDim() % 2 != 0 || actor.outputDim() < 2)
    throw Error(msg("policy: actor output has ", actor.outputDim(),
                    " rows, expected 2 x act_dim (mu, log std)"));
  act_dim_ = actor.outputDim() / 2;
  if (state_mean.size() != obs_dim_ || state_inv_std.size() != obs_dim_)
    throw Error(msg("policy: state statistics of size ", state_mean.size(), " / ",
                    state_inv_std.size(), " for an actor taking ", obs_dim_, " inputs"));
  nn::MlpConfig shape = actor.config();
  shape.sizes.back() = act_dim_;
  shape.dropout = 0.0;
  net_ = nn::Mlp(shape, 0);
  const int last = actor.numLayers() - 1;
  for (int l = 0; l < last; ++l) {
    net_.weight(l) = actor.weight(l);
    net_.bias(l) = actor.bias(l);
  }
  net_.weight(last) = actor.weight(last).topRows(act_dim_);
  net_.bias(last) = actor.bias(last).head(act_dim_);
  // W ((x - mean) * inv) + b = (W diag(inv)) x + (b - W diag(inv) mean), in double.
  const Eigen::MatrixXd w =
      net_.weight(0).cast<double>() * state_inv_std.cast<double>().asDiagonal();
  const Eigen::VectorXd b = net_.bias(0).cast<double>() - w * state_mean.cast<double>();
  net_.weight(0) = w.cast<float>();
  net_.bias(0) = b.cast<float>();
  prepare();
}

void Policy::prepare() {
  net_.reserve(1);
}

void Policy::act(const float* obs, float* action) {
  const Eigen::Map<const nn::Matrix> x(obs, obs_dim_, 1);
  const nn::ConstRef mu = net_.forward(x, false);
  for (int i = 0; i < act_dim_; ++i) action[i] = std::tanh(mu(i, 0));
}

void Policy::actBatch(const nn::ConstRef& obs, nn::Ref out) {
  if (obs.rows() != obs_dim_ || out.rows() != act_dim_ || out.cols() != obs.cols())
    throw Error(msg("policy: observations ", obs.rows(), "x", obs.cols(), " and actions ",
                    out.rows(), "x", out.cols(), " do not fit obs_dim ", obs_dim_, ", act_dim ",
                    act_dim_));
  out = net_.forward(obs, false).array().tanh().matrix();
}

void Policy::write(nn::ByteWriter& out) const {
  out.pod<std::int32_t>(obs_dim_);
  out.pod<std::int32_t>(act_dim_);
  net_.write(out);
}

Policy Policy::read(nn::ByteReader& in) {
  Policy p;
  p.obs_dim_ = in.pod<std::int32_t>("policy obs_dim");
  p.act_dim_ = in.pod<std::int32_t>("policy act_dim");
  p.net_ = nn::Mlp::read(in);
  if (p.net_.inputDim() != p.obs_dim_ || p.net_.outputDim() != p.act_dim_ || p.obs_dim_ < 1 ||
      p.act_dim_ < 1)
    throw Error(msg(in.source(), ": policy obs_dim ", p.obs_dim_, " / act_dim ", p.act_dim_,
                    " do not match its network (", p.net_.inputDim(), " -> ", p.net_.outputDim(),
                    ")"));
  p.prepare();
  return p;
}

void Policy::save(const std::string& path) const {
  nn::saveObject(*this, path, kPolicyKind);
}

Policy Policy::load(const std::string& path) {
  return nn::loadObject<Policy>(path, kPolicyKind);
}

}  // namespace prec::policy
