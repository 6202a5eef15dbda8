#include "users/noise.h"

#include <cmath>

#include <yaml-cpp/yaml.h>

#include "users/labeler.h"
#include "util/error.h"

namespace prec::users {

NoiseLevel loadNoiseLevel(const std::string& yaml_path, int level) {
  NoiseLevel n;
  if (level == 0) return n;
  if (level != 1 && level != 2) throw Error(msg("noise level ", level, " is not one of 0, 1, 2"));
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const std::exception& e) {
    throw Error(msg("noise: cannot read ", yaml_path, ": ", e.what()));
  }
  const std::string key = "level" + std::to_string(level);
  const YAML::Node l = root["noise"][key];
  if (!l) throw Error(msg(yaml_path, " has no noise.", key));
  n.level = level;
  for (const char* k : {"beta", "myopic", "mistake", "skip", "equal"})
    if (!l[k]) throw Error(msg(yaml_path, ": noise.", key, ".", k, " is missing"));
  n.beta = l["beta"].as<double>();
  n.myopic = l["myopic"].as<double>();
  n.mistake = l["mistake"].as<double>();
  n.skip = l["skip"].as<double>();
  n.equal = l["equal"].as<double>();
  if (!(n.beta > 0)) throw Error(msg("noise.", key, ".beta ", n.beta, " must be > 0"));
  if (!(n.myopic > 0 && n.myopic <= 1))
    throw Error(msg("noise.", key, ".myopic ", n.myopic, " is not in (0, 1]"));
  for (double p : {n.mistake, n.skip})
    if (!(p >= 0 && p <= 1)) throw Error(msg("noise.", key, ": probability ", p, " not in [0, 1]"));
  if (!(n.equal >= 0)) throw Error(msg("noise.", key, ".equal ", n.equal, " must be >= 0"));
  return n;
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
