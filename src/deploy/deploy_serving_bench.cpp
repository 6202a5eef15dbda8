// Serving speed in one process, the baselines of the policy server's figures:
//  - action latency: Policy::act on one observation at Hopper (obs 11, act 3) and Ant (27, 8)
//    sizes with the IQL actor's hidden widths, p50 / p99 / max over many single calls
//    (goal: p99 < 50 us);
//  - closed-loop stepping: Env::step with the action of the same policy on the new observation,
//    steps per second, resetting when an episode ends (the sim node's auto_reset), against which
//    the ROS closed loop (sim and server nodelets in one manager) is compared.
// usage: deploy_serving_bench [--policy FILE (a bundle's policy_<c>.bin) --env E]
//                             [--calls N] [--steps N] [--hidden 256,256,256]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "nn/mlp.h"
#include "nn/rng.h"
#include "policy/policy.h"
#include "util/error.h"
#include "world/env.h"

namespace {

using Clock = std::chrono::steady_clock;
constexpr std::uint64_t kStreamBenchActor = 0x5e41;  // random actor weights
constexpr std::uint64_t kStreamBenchObs = 0x5e42;    // random observations

prec::policy::Policy randomPolicy(int obs, int act, const std::vector<int>& hidden) {
  prec::nn::MlpConfig c;
  c.sizes.push_back(obs);
  c.sizes.insert(c.sizes.end(), hidden.begin(), hidden.end());
  c.sizes.push_back(2 * act);
  const prec::nn::Mlp actor(c, prec::nn::deriveSeed(0, kStreamBenchActor));
  return prec::policy::Policy(actor, prec::nn::Vector::Zero(obs), prec::nn::Vector::Ones(obs));
}

void latency(const char* name, prec::policy::Policy& p, int calls) {
  std::srand(static_cast<unsigned>(prec::nn::deriveSeed(0, kStreamBenchObs)));
  std::vector<float> obs(static_cast<std::size_t>(p.obsDim()) * 64), action(p.actDim());
  for (float& x : obs) x = static_cast<float>(std::rand()) / RAND_MAX - 0.5f;
  for (int i = 0; i < 1000; ++i) p.act(obs.data(), action.data());  // warm caches
  std::vector<double> us(static_cast<std::size_t>(calls));
  for (int i = 0; i < calls; ++i) {
    const float* o = obs.data() + (i % 64) * p.obsDim();
    const auto t0 = Clock::now();
    p.act(o, action.data());
    us[i] = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
  }
  std::sort(us.begin(), us.end());
  const auto q = [&](double f) { return us[static_cast<std::size_t>(f * (us.size() - 1))]; };
  std::printf(
      "act latency %-7s obs %2d act %d: p50 %.2f us  p99 %.2f us  max %.1f us  (%d calls)%s\n",
      name, p.obsDim(), p.actDim(), q(0.5), q(0.99), us.back(), calls,
      q(0.99) < 50 ? "" : "  ABOVE the 50 us goal");
}

void stepping(const std::string& env_name, prec::policy::Policy& p, int steps) {
  auto env = prec::world::makeEnv(env_name);
  if (env->obsDim() != p.obsDim() || env->actDim() != p.actDim())
    throw prec::Error(prec::msg("--policy: takes ", p.obsDim(), " -> ", p.actDim(), ", env ",
                                env_name, " has ", env->obsDim(), " -> ", env->actDim()));
  std::uint64_t seed = 0;
  Eigen::VectorXd obs = env->reset(seed);
  Eigen::VectorXf obs_f(p.obsDim());
  Eigen::VectorXd action(p.actDim());
  Eigen::VectorXf action_f(p.actDim());
  int episodes = 1;
  const auto t0 = Clock::now();
  for (int i = 0; i < steps; ++i) {
    obs_f = obs.cast<float>();
    p.act(obs_f.data(), action_f.data());
    action = action_f.cast<double>();
    prec::world::StepResult r = env->step(action);
    obs = std::move(r.obs);
    if (r.terminated || r.truncated) {
      obs = env->reset(++seed);
      ++episodes;
    }
  }
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("in-process closed loop %s: %.0f steps/s (%d steps, %d episodes, %.2f s)\n",
              env_name.c_str(), steps / s, steps, episodes, s);
}

std::vector<int> parseInts(const std::string& text) {
  std::vector<int> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) out.push_back(std::stoi(item));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string policy_path, env = "hopper";
  int calls = 100000, steps = 20000;
  std::vector<int> hidden = {256, 256, 256};
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (i + 1 >= argc) throw prec::Error(prec::msg(a, ": needs a value"));
      const std::string v = argv[++i];
      if (a == "--policy")
        policy_path = v;
      else if (a == "--env")
        env = v;
      else if (a == "--calls")
        calls = std::stoi(v);
      else if (a == "--steps")
        steps = std::stoi(v);
      else if (a == "--hidden")
        hidden = parseInts(v);
      else
        throw prec::Error(prec::msg("unknown flag ", a));
    }
    prec::policy::Policy hopper = randomPolicy(11, 3, hidden), ant = randomPolicy(27, 8, hidden);
    latency("hopper", hopper, calls);
    latency("ant", ant, calls);
    if (!policy_path.empty()) {
      prec::policy::Policy p = prec::policy::Policy::load(policy_path);
      latency(env.c_str(), p, calls);
      stepping(env, p, steps);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "deploy_serving_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
