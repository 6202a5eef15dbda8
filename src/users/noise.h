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

namespace prec::users {

struct NoiseLevel {
  int level = 0;         // 0 = no noise
  double beta = 1.0;     // stochastic inverse temperature
  double myopic = 1.0;   // lambda_myo
  double mistake = 0.0;  // eps
  double skip = 0.0;     // p_skip
  double equal = 0.0;    // delta
};

// Level 0 is noise-free; levels 1 and 2 come from the noise: section (level1, level2) of
// paper.yaml. Throws prec::Error naming the level or key.
NoiseLevel loadNoiseLevel(const std::string& yaml_path, int level);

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
