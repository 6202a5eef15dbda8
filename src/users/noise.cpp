#include "users/noise.h"

#include <cmath>

#include "users/labeler.h"
#include "util/error.h"

namespace prec::users {

namespace {
NoiseLevel levelFrom(const ConfigSection& l, int level) {
  NoiseLevel n;
  n.level = level;
  n.beta = l.get<double>("beta");
  n.myopic = l.get<double>("myopic");
  n.mistake = l.get<double>("mistake");
  n.skip = l.get<double>("skip");
  n.equal = l.get<double>("equal");
  if (!(n.beta > 0)) l.fail("beta", "must be > 0");
  if (!(n.myopic > 0 && n.myopic <= 1)) l.fail("myopic", "is not in (0, 1]");
  if (!(n.mistake >= 0 && n.mistake <= 1)) l.fail("mistake", "is not a probability in [0, 1]");
  if (!(n.skip >= 0 && n.skip <= 1)) l.fail("skip", "is not a probability in [0, 1]");
  if (!(n.equal >= 0)) l.fail("equal", "must be >= 0");
  return n;
}
}  // namespace

NoiseConfig noiseConfigFrom(const ConfigSection& section) {
  NoiseConfig c;
  c.level1 = levelFrom(section.sub("level1"), 1);
  c.level2 = levelFrom(section.sub("level2"), 2);
  section.rejectUnknown();
  return c;
}

NoiseLevel noiseLevel(const NoiseConfig& config, int level) {
  if (level == 0) return NoiseLevel{};
  if (level == 1) return config.level1;
  if (level == 2) return config.level2;
  throw Error(msg("noise level ", level, " is not one of 0, 1, 2"));
}

data::NoiseType drawNoiseType(const NoiseLevel& level, std::mt19937_64& rng) {
  if (level.level == 0) return data::NoiseType::kNone;
  return static_cast<data::NoiseType>(std::uniform_int_distribution<int>(1, 5)(rng));
}

NoisyLabel applyNoise(data::NoiseType type, double s, double s_myopic, double eta,
                      const NoiseLevel& level, std::mt19937_64& rng) {
  using data::NoiseType;
  NoisyLabel out;
  out.type = type;
  out.value = cleanLabel(s, eta);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  switch (type) {
    case NoiseType::kNone:
      break;
    case NoiseType::kStochastic: {
      const double p1 = 1.0 / (1.0 + std::exp(-level.beta * (s - eta)));
      out.value = unit(rng) < p1 ? 1.0f : 0.0f;
      break;
    }
    case NoiseType::kMyopic:
      out.value = cleanLabel(s_myopic, eta);
      break;
    case NoiseType::kMistake:
      if (unit(rng) < level.mistake) out.value = 1.0f - out.value;
      break;
    case NoiseType::kSkip:
      if (unit(rng) < level.skip) out.weight = 0.0f;
      break;
    case NoiseType::kEqual:
      if (std::abs(s - eta) < level.equal) out.value = 0.5f;
      break;
  }
  return out;
}

}  // namespace prec::users
