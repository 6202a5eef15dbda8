#include "world/planner_mppi.h"

#include <algorithm>
#include <cmath>

#include "util/error.h"

namespace prec::world {

namespace {
void copyState(const mjModel* m, const mjData* src, mjData* dst) {
  dst->time = src->time;
  std::copy_n(src->qpos, m->nq, dst->qpos);
  std::copy_n(src->qvel, m->nv, dst->qvel);
  std::copy_n(src->act, m->na, dst->act);
  std::copy_n(src->qacc_warmstart, m->nv, dst->qacc_warmstart);
}
}  // namespace

MppiPlanner::MppiPlanner(const mjModel* env_model, double env_dt, const PlannerConfig& s,
                         const LinearPolicy* prior)
    : config_(s),
      model_(mj_copyModel(nullptr, env_model)),
      nu_(env_model->nu),
      env_dt_(env_dt),
      workers_(std::max(1, s.threads)) {
  if (s.horizon < 1 || s.knots < 2 || s.samples < 1 || s.noise < 0 || s.temperature < 0 ||
      s.substeps < 0)
    throw Error(msg("planner settings: horizon ", s.horizon, " knots ", s.knots, " samples ",
                    s.samples, " noise ", s.noise, " temperature ", s.temperature, " substeps ",
                    s.substeps, " (need horizon>=1, knots>=2, samples>=1, the rest >=0)"));
  if (s.euler) model_->opt.integrator = mjINT_EULER;
  if (s.substeps > 0) model_->opt.timestep = env_dt / s.substeps;
  for (int w = 0; w < workers_.threads(); ++w) data_.push_back(makeData(model_.get()));
  knot_spacing_ = static_cast<double>(s.horizon) / (s.knots - 1);
  ctrlRange(env_model, &lo_, &hi_);
  prior_ = prior;
  if (prior_ && prior_->actDim() != nu_)
    throw Error(msg("planner prior for ", prior_->env, ": action dim ", prior_->actDim(),
                    ", the model has ", nu_));
  // Open loop the knots are the controls; around a prior they are a residual that may undo
  // the prior's action anywhere in the range.
  residual_lo_ = lo_;
  residual_hi_ = hi_;
  if (prior_)
    for (int j = 0; j < nu_; ++j) {
      residual_lo_[j] = lo_[j] - hi_[j];
      residual_hi_[j] = hi_[j] - lo_[j];
    }
  candidates_.resize(static_cast<std::size_t>(s.samples) * s.knots * nu_);
  costs_.resize(s.samples);
  reset(0);
}

void MppiPlanner::reset(std::uint64_t seed) {
  nominal_.assign(static_cast<std::size_t>(config_.knots) * nu_, 0.0);
  last_ctrl_.assign(nu_, 0.0);
  rng_.seed(seed);
}

double MppiPlanner::control(const double* knots, double s, int j) const {
  double k = std::clamp(s / knot_spacing_, 0.0, static_cast<double>(config_.knots - 1));
  int k0 = std::min(static_cast<int>(k), config_.knots - 2);
  double f = k - k0;
  return (1 - f) * knots[k0 * nu_ + j] + f * knots[(k0 + 1) * nu_ + j];
}

void MppiPlanner::priorAction(const mjData* d, const PlannerTask& task, double* obs,
                              double* base) const {
  if (!prior_) {
    std::fill_n(base, nu_, 0.0);
    return;
  }
  observe(task.spec(), model_.get(), d, obs);
  prior_->act(obs, base);
}

void MppiPlanner::rollout(int sample, int worker, const mjData* start, const PlannerTask& task) {
  const mjModel* m = model_.get();
  mjData* d = data_[worker].get();
  copyState(m, start, d);
  const double* knots = candidates_.data() + static_cast<std::size_t>(sample) * nominal_.size();
  const int substeps = config_.substeps > 0
                           ? config_.substeps
                           : static_cast<int>(std::lround(env_dt_ / m->opt.timestep));
  std::vector<double> u(nu_), prev(last_ctrl_), base(nu_), obs(prior_ ? prior_->obsDim() : 0);
  double cost = 0;
  for (int t = 0; t < config_.horizon; ++t) {
    priorAction(d, task, obs.data(), base.data());
    for (int j = 0; j < nu_; ++j)
      u[j] = d->ctrl[j] = std::clamp(base[j] + control(knots, t, j), lo_[j], hi_[j]);
    const double x_before = d->qpos[0];
    for (int k = 0; k < substeps; ++k) mj_step(m, d);
    cost += task.stepCost(m, d, x_before, env_dt_, u.data(), prev.data());
    if (!task.healthy(m, d)) {
      cost += task.weights().fall_penalty * (config_.horizon - t);
      break;
    }
    if (task.overTilted(d)) cost += task.weights().fall_penalty;
    prev = u;
  }
  costs_[sample] = cost;
}

Eigen::VectorXd MppiPlanner::act(const mjData* d, const PlannerTask& task) {
  const int nk = config_.knots;
  const std::size_t plan = nominal_.size();
  // Candidate 0 is the nominal itself, so a good warm-started plan is never lost.
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < config_.samples; ++i) {
    double* c = candidates_.data() + i * plan;
    for (int k = 0; k < nk; ++k)
      for (int j = 0; j < nu_; ++j) {
        double half = 0.5 * (hi_[j] - lo_[j]);
        double eps = i == 0 ? 0.0 : config_.noise * half * normal(rng_);
        c[k * nu_ + j] = std::clamp(nominal_[k * nu_ + j] + eps, residual_lo_[j], residual_hi_[j]);
        // Around a prior, candidate 1 is the prior alone: a drifted residual can always be
        // dropped. (Its noise is still drawn, so the other candidates do not change.)
        if (prior_ && i == 1) c[k * nu_ + j] = 0.0;
      }
  }
  workers_.run(config_.samples, [&](int i, int w) { rollout(i, w, d, task); });

  // lambda scales with the cost gap between the best and the best quarter, so the many
  // rollouts that fall (and pay the fall penalty) do not flatten the weights.
  std::vector<double> sorted(costs_);
  const std::size_t elite = sorted.size() / 4;
  std::nth_element(sorted.begin(), sorted.begin() + elite, sorted.end());
  const double quartile = sorted[elite];
  const double best = *std::min_element(costs_.begin(), costs_.end());
  best_cost_ = best;
  const double lambda = config_.temperature * (quartile - best) + 1e-12;
  std::vector<double> mean(plan, 0.0);
  double total = 0;
  for (int i = 0; i < config_.samples; ++i) {
    // With temperature 0 only the best candidate(s) keep weight: predictive sampling.
    double w = config_.temperature > 0 ? std::exp(-(costs_[i] - best) / lambda)
                                       : (costs_[i] == best ? 1.0 : 0.0);
    total += w;
    const double* c = candidates_.data() + i * plan;
    for (std::size_t q = 0; q < plan; ++q) mean[q] += w * c[q];
  }
  for (double& q : mean) q /= total;

  Eigen::VectorXd a(nu_);
  std::vector<double> base(nu_), obs(prior_ ? prior_->obsDim() : 0);
  priorAction(d, task, obs.data(), base.data());
  for (int j = 0; j < nu_; ++j)
    a[j] = std::clamp(base[j] + control(mean.data(), 0, j), lo_[j], hi_[j]);
  // Warm start: the nominal for the next step is this plan shifted by one env step.
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nu_; ++j)
      nominal_[k * nu_ + j] =
          (prior_ ? config_.residual_decay : 1.0) * control(mean.data(), k * knot_spacing_ + 1, j);
  for (int j = 0; j < nu_; ++j) last_ctrl_[j] = a[j];
  return a;
}

}  // namespace prec::world
