#include "learning/reward_models/reward_models_config.h"

namespace prec::learning {
namespace {

// Reads a key and checks it, so the checks sit beside the reads.
class Reader {
 public:
  explicit Reader(const ConfigSection& s) : s_(s) {}
  int atLeast(const std::string& key, int least) const {
    const int v = s_.get<int>(key);
    if (v < least) s_.fail(key, msg("is not >= ", least));
    return v;
  }
  int anyInt(const std::string& key) const { return s_.get<int>(key); }
  double positive(const std::string& key) const {
    const double v = s_.get<double>(key);
    if (!(v > 0)) s_.fail(key, "is not > 0");
    return v;
  }
  double nonNegative(const std::string& key) const {
    const double v = s_.get<double>(key);
    if (!(v >= 0)) s_.fail(key, "is not >= 0");
    return v;
  }
  double dropout(const std::string& key) const {
    const double v = s_.get<double>(key);
    if (!(v >= 0 && v < 1)) s_.fail(key, "is not in [0, 1)");
    return v;
  }
  std::vector<int> widths(const std::string& key) const {
    const auto w = s_.get<std::vector<int>>(key);
    for (int h : w)
      if (h < 1) s_.fail(key, msg("has a width ", h, ", not >= 1"));
    return w;
  }

 private:
  const ConfigSection& s_;
};

}  // namespace

RewardModelsConfig rewardModelsConfigFrom(const ConfigSection& section) {
  const Reader r(section);
  RewardModelsConfig c;
  c.pooled_epochs = r.atLeast("pooled_epochs", 1);
  c.indiv_epochs = r.atLeast("indiv_epochs", 1);
  c.idemb_embedding_dim = r.atLeast("idemb_embedding_dim", 1);
  c.idemb_embedding_init_std = r.nonNegative("idemb_embedding_init_std");
  c.idemb_embedding_lr = r.positive("idemb_embedding_lr");
  c.idemb_hidden = r.widths("idemb_hidden");
  c.idemb_dropout = r.dropout("idemb_dropout");
  c.idemb_lr = r.positive("idemb_lr");
  c.idemb_weight_decay = r.nonNegative("idemb_weight_decay");
  c.idemb_batch = r.anyInt("idemb_batch");
  c.idemb_epochs = r.atLeast("idemb_epochs", 1);
  c.idemb_new_user_epochs = r.atLeast("idemb_new_user_epochs", 1);
  c.vpl_latent = r.atLeast("vpl_latent", 1);
  c.vpl_encoder_hidden = r.widths("vpl_encoder_hidden");
  c.vpl_hidden = r.widths("vpl_hidden");
  c.vpl_dropout = r.dropout("vpl_dropout");
  c.vpl_kl_weight = r.nonNegative("vpl_kl_weight");
  c.vpl_lr = r.positive("vpl_lr");
  c.vpl_weight_decay = r.nonNegative("vpl_weight_decay");
  c.vpl_users_per_batch = r.anyInt("vpl_users_per_batch");
  c.vpl_epochs = r.atLeast("vpl_epochs", 1);
  c.rldhp_ensemble = r.atLeast("rldhp_ensemble", 1);
  c.rldhp_latent = r.atLeast("rldhp_latent", 1);
  c.rldhp_encoder_hidden = r.widths("rldhp_encoder_hidden");
  c.rldhp_decoder_hidden = r.widths("rldhp_decoder_hidden");
  c.rldhp_phi = r.nonNegative("rldhp_phi");
  c.rldhp_dropout = r.dropout("rldhp_dropout");
  c.rldhp_lr = r.positive("rldhp_lr");
  c.rldhp_weight_decay = r.nonNegative("rldhp_weight_decay");
  c.rldhp_batch = r.anyInt("rldhp_batch");
  c.rldhp_epochs = r.atLeast("rldhp_epochs", 1);
  section.rejectUnknown();
  return c;
}

RewardModelConfig rewardModelConfigFrom(const Config& config) {
  return {rewardModelsConfigFrom(config.section("reward_models")), clusteringConfigFrom(config),
          sprConfigFrom(config.section("spr"))};
}

}  // namespace prec::learning
