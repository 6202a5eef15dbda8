// `prec spr train`: SPR encoder pretraining on a pool (src/learning/spr). Thin: parsing and
// printing only. Prints the loss curve, saves the frozen encoder, and reports the size of
// the feature cache over all of the pool's segments.
// `prec spr probe`: how much of the descriptors phi a linear read-out of a frozen encoder's
// segment features recovers on held-out segments (src/eval/feature_probe).
#include <chrono>
#include <cstdio>

#include "command.h"
#include "data/pool.h"
#include "eval/feature_probe.h"
#include "learning/spr.h"
#include "learning/spr_features.h"
#include "users/descriptors.h"
#include "util/config.h"
#include "util/error.h"
#include "util/progress.h"

namespace prec::cli {
namespace {

const char* kUsage =
    "usage: prec spr train --pool FILE --out encoder.bin [--config FILE] [--config-dir DIR]\n"
    "                      [--epochs N] [--seed S] [--quiet]\n"
    "  --config  run config whose spr: section is read (default DIR/paper.yaml, DIR = ./config\n"
    "            or the installed share/prec/config)\n"
    "       prec spr probe --pool FILE --encoder FILE [--seed 0] [--ridge 1] [--config-dir DIR]\n"
    "  held-out R^2 of each descriptor from a ridge fit on the segment means of the encoder's\n"
    "  features, against the same fit on the segment means of (s, a), of (s, a) with their\n"
    "  squares, and with their squared step differences as well; the segments split in halves\n"
    "  by episode with --seed (a markdown table)\n";

int train(const Flags& f) {
  const std::string poolPath = f.require("pool"), out = f.require("out");
  learning::SprConfig config =
      learning::sprConfigFrom(Config::load(configFile(f, "config", "paper.yaml")).section("spr"));
  config.epochs = static_cast<int>(f.getInt("epochs", config.epochs));
  config.seed = static_cast<std::uint64_t>(f.getInt("seed", static_cast<long long>(config.seed)));
  config.validate();
  const data::Pool pool = data::loadPool(poolPath);
  std::printf("spr: %zu transitions (obs %d, act %d) from %s; encoder %d", pool.size(),
              pool.obs_dim, pool.act_dim, poolPath.c_str(), pool.obs_dim + pool.act_dim);
  for (int h : config.hidden) std::printf("-%d", h);
  std::printf("-%d, dropout %g, AdamW lr %g wd %g, batch %d, %d epochs, seed %llu\n", config.latent,
              config.dropout, config.lr, config.weight_decay, config.batch, config.epochs,
              static_cast<unsigned long long>(config.seed));
  const learning::SprTransitions data = learning::poolTransitions(pool);
  ProgressBar bar("spr epochs", static_cast<std::uint64_t>(config.epochs), !f.has("quiet"));
  learning::SprResult r = learning::trainSpr(data, config, [&](int, double loss) {
    bar.setNote(msg("loss ", loss));
    bar.advance();
  });
  bar.finish();
  std::printf("epoch  loss (MSE of the z-scored s'-s)\n");
  for (std::size_t e = 0; e < r.lossCurve.size(); ++e)
    std::printf("%5zu  %.6f\n", e + 1, r.lossCurve[e]);
  std::printf("trained in %.1f s (%.2f s/epoch)\n", r.seconds,
              r.seconds / std::max<std::size_t>(1, r.lossCurve.size()));
  r.encoder.save(out);
  std::printf("encoder saved to %s\n", out.c_str());
  const auto t0 = std::chrono::steady_clock::now();
  const learning::FeatureCache cache = learning::buildFeatureCache(
      r.encoder, data.states, data.actions, pool.segment_starts, pool.segment_length);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("feature cache: %d segments x %d steps x %d floats = %.1f MB, built in %.2f s\n",
              cache.numSegments(), cache.segmentLength, r.encoder.latentDim(),
              double(cache.bytes()) / 1e6, s);
  return 0;
}

int probe(const Flags& f) {
  const std::string poolPath = f.require("pool"), encoderPath = f.require("encoder");
  const double ridge = f.getDouble("ridge", 1.0);
  const long long seed = f.getInt("seed", 0);
  if (seed < 0) throw Error(msg("flag --seed ", seed, ": must be >= 0"));
  const data::Pool pool = data::loadPool(poolPath);
  learning::Encoder encoder = learning::Encoder::load(encoderPath);
  if (encoder.obsDim() != pool.obs_dim || encoder.actDim() != pool.act_dim)
    throw Error(msg("flag --encoder ", encoderPath, ": encodes obs ", encoder.obsDim(), " / act ",
                    encoder.actDim(), ", the pool ", poolPath, " has ", pool.obs_dim, " / ",
                    pool.act_dim));
  const users::DescriptorConfig descriptors = users::descriptorConfig(
      users::descriptorsConfigFrom(
          Config::load(configDir(f) + "/descriptors.yaml").section("descriptors")),
      pool.env);
  const eval::DescriptorProbe p =
      eval::probeDescriptors(pool, encoder, descriptors, static_cast<std::uint64_t>(seed), ridge);
  std::printf("%s", eval::formatProbe(p).c_str());
  return 0;
}

int runSpr(const std::vector<std::string>& args) {
  if (args.size() >= 2 && args[1] == "train")
    return train(
        Flags(args, 2, {"pool", "out", "config", "config-dir", "epochs", "seed", "quiet"}));
  if (args.size() >= 2 && args[1] == "probe")
    return probe(Flags(args, 2, {"pool", "encoder", "seed", "ridge", "config-dir"}));
  std::fprintf(stderr, "%s", kUsage);
  return 2;
}

const bool kRegistered = registerCommand(
    {"spr",
     "pretrain the SPR encoder on a pool (loss curve, encoder file); probe what it carries of phi",
     &runSpr, kUsage});

}  // namespace
}  // namespace prec::cli
