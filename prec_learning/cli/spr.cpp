// `prec spr train`: SPR encoder pretraining on a pool (src/learning/spr). Thin: parsing and
// printing only. Prints the loss curve, saves the frozen encoder, and reports the size of
// the feature cache over all of the pool's segments.
#include <chrono>
#include <cstdio>

#include "command.h"
#include "data/pool.h"
#include "learning/spr.h"
#include "learning/spr_features.h"
#include "util/config.h"
#include "util/error.h"
#include "util/progress.h"

namespace prec::cli {
namespace {

const char* kUsage =
    "usage: prec spr train --pool FILE --out encoder.bin [--config FILE] [--config-dir DIR]\n"
    "                      [--epochs N] [--seed S] [--quiet]\n"
    "  --config  run config whose spr: section is read (default DIR/paper.yaml, DIR = ./config\n"
    "            or the installed share/prec/config)\n";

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

int runSpr(const std::vector<std::string>& args) {
  if (args.size() < 2 || args[1] != "train") {
    std::fprintf(stderr, "%s", kUsage);
    return 2;
  }
  return train(Flags(args, 2, {"pool", "out", "config", "config-dir", "epochs", "seed", "quiet"}));
}

const bool kRegistered = registerCommand(
    {"spr", "pretrain the SPR encoder on a pool (loss curve, encoder file)", &runSpr, kUsage});

}  // namespace
}  // namespace prec::cli
