#pragma once
// B-Pref teacher noise adapted to single-segment threshold labels (paper appendix
// "Noise Injection"). For each label one type is drawn uniformly from the five, then:
//   stochastic: y ~ Bernoulli(sigmoid(beta (S - eta)))
//   myopic:     y = 1[S_myopic > eta], S_myopic from descriptors with u_t ~ lambda^(T-t)
//   mistake:    y = 1 - y with probability eps
//   skip:       weight = 0 with probability p_skip (the value stays clean)
//   equal:      y = 0.5 when |S - eta| < delta
#include <cstdint>
#include <random>
#include <string>

#include "data/label_io.h"
#include "util/config.h"

namespace prec::users {

// One noise level's parameters. A default-constructed level is level 0, no noise (the
// parameters of levels 1 and 2 live only in the noise: section of the run config).
struct NoiseLevel {
  int level = 0;         // 0 = no noise
  double beta = 0;       // stochastic inverse temperature
  double myopic = 1.0;   // lambda_myo; 1 weighs every step alike (level 0 has no myopia)
  double mistake = 0.0;  // eps
  double skip = 0.0;     // p_skip
  double equal = 0.0;    // delta
};

// The noise: section of a run config (config/paper.yaml): levels 1 and 2.
struct NoiseConfig {
  NoiseLevel level1;
  NoiseLevel level2;
};
// Throws prec::Error naming the key and the file when one is missing or out of range.
NoiseConfig noiseConfigFrom(const ConfigSection& section);
// Level 0 (no noise), 1 or 2; throws naming the value otherwise.
NoiseLevel noiseLevel(const NoiseConfig& config, int level);

struct NoisyLabel {
  float value = 0;
  float weight = 1;
  data::NoiseType type = data::NoiseType::kNone;
};

// Applies one given type to a label with score s (and its myopic score). rng draws at most
// one uniform, so a label's result depends only on its own stream.
NoisyLabel applyNoise(data::NoiseType type, double s, double s_myopic, double eta,
                      const NoiseLevel& level, std::mt19937_64& rng);

// Level 0: the clean label. Otherwise draws the type uniformly, then applies it.
data::NoiseType drawNoiseType(const NoiseLevel& level, std::mt19937_64& rng);

// True when the label that training sees differs from the clean one (value changed or
// weight zeroed). This is the "share of labels changed" of the paper.
inline bool changed(const NoisyLabel& n, float clean) {
  return n.value != clean || n.weight == 0;
}

}  // namespace prec::users
