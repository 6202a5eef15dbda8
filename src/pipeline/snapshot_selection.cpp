#include "pipeline/snapshot_selection.h"

#include "util/error.h"

namespace prec::pipeline {

SnapshotSelectionConfig snapshotSelectionConfigFrom(const ConfigSection& section) {
  SnapshotSelectionConfig c;
  c.every = section.get<long>("every");
  if (c.every < 0) section.fail("every", msg("value ", c.every, " is negative"));
  c.episodes = section.get<int>("episodes");
  if (c.episodes < 1) section.fail("episodes", msg("value ", c.episodes, " is not >= 1"));
  c.seed = section.get<std::uint64_t>("seed");
  c.max_steps = section.get<int>("max_steps");
  if (c.max_steps < 0) section.fail("max_steps", msg("value ", c.max_steps, " is negative"));
  section.rejectUnknown();
  return c;
}

std::vector<long> candidateSteps(long steps, long every) {
  std::vector<long> out;
  if (every > 0)
    for (long s = every; s < steps; s += every) out.push_back(s);
  out.push_back(steps);
  return out;
}

std::vector<world::RolloutEpisode> selectionEpisodes(const std::string& env, policy::Policy& policy,
                                                     const SnapshotSelectionConfig& config) {
  return world::rolloutEpisodes(
      env, [&policy](const float* obs, float* action) { policy.act(obs, action); }, config.episodes,
      config.seed, config.max_steps);
}

SnapshotScore scoreEpisodes(long step, const std::vector<world::RolloutEpisode>& episodes,
                            const StepRewardFn& reward) {
  SnapshotScore s;
  s.step = step;
  s.episodes = static_cast<int>(episodes.size());
  double sum = 0;
  long count = 0;
  for (const world::RolloutEpisode& e : episodes) {
    s.ended_early += e.endedEarly() ? 1 : 0;
    if (e.length() == 0) continue;
    sum += reward(e.states, e.actions).cast<double>().sum();
    count += e.length();
  }
  s.reward_per_step = count > 0 ? sum / double(count) : 0.0;
  return s;
}

std::size_t chooseSnapshot(const std::vector<SnapshotScore>& candidates, double max_early_rate) {
  if (candidates.empty()) throw Error("snapshot selection: no candidates");
  auto safe = [&](const SnapshotScore& s) {
    return double(s.ended_early) <= max_early_rate * double(s.episodes);
  };
  // a is better than b (the later step when they tie).
  auto better = [&](const SnapshotScore& a, const SnapshotScore& b) {
    if (safe(a) != safe(b)) return safe(a);
    if (safe(a)) {
      if (a.reward_per_step != b.reward_per_step) return a.reward_per_step > b.reward_per_step;
    } else if (a.ended_early != b.ended_early) {
      return a.ended_early < b.ended_early;
    }
    return a.step > b.step;
  };
  std::size_t best = 0;
  for (std::size_t i = 1; i < candidates.size(); ++i)
    if (better(candidates[i], candidates[best])) best = i;
  return best;
}

}  // namespace prec::pipeline
