#pragma once
// The reward_models: section of a run config: the settings of the welfare baselines' reward
// models (config/paper.yaml documents every key, docs/reward-models.md every choice). The
// keys are flat, prefixed by method, so a file based on paper.yaml overrides them one by one.
// PREC(K) reads PREC's own sections instead.
#include <cstdint>
#include <vector>

#include "learning/baselines/clustering_method.h"
#include "learning/spr.h"
#include "util/config.h"

namespace prec::learning {

struct RewardModelsConfig {
  // Pooled: one reward_heads: ensemble on every label, no identities.
  int pooled_epochs = 0;
  // Indiv: one reward_heads: ensemble per user on that user's labels alone.
  int indiv_epochs = 0;
  // IdEmb: an MLP on [standardised (s, a); e_user], e_user a learnable identity embedding.
  int idemb_embedding_dim = 0;
  double idemb_embedding_init_std = 0;
  double idemb_embedding_lr = 0;
  std::vector<int> idemb_hidden;
  double idemb_dropout = 0;
  double idemb_lr = 0;
  double idemb_weight_decay = 0;
  int idemb_batch = 0;  // labels per minibatch; <= 0 means full batch
  int idemb_epochs = 0;
  int idemb_new_user_epochs = 0;  // embedding-only steps for a user added after fitting
  // VPL: a set encoder of a user's (segment, label) pairs into N(mu, diag sigma^2) over z,
  // and a z-conditioned per-step reward on the frozen features.
  int vpl_latent = 0;
  std::vector<int> vpl_encoder_hidden;
  std::vector<int> vpl_hidden;  // the reward decoder's hidden widths
  double vpl_dropout = 0;       // the reward decoder's, training only
  double vpl_kl_weight = 0;
  double vpl_lr = 0;
  double vpl_weight_decay = 0;
  int vpl_users_per_batch = 0;  // users per minibatch; <= 0 means every user
  int vpl_epochs = 0;
  // RLDHP: an ensemble of per-step encoder (features -> N(mu, sigma^2)) / decoder
  // (z -> reward) pairs, KL penalty phi toward N(0, I), aggregated by KL-based confidence.
  int rldhp_ensemble = 0;
  int rldhp_latent = 0;
  std::vector<int> rldhp_encoder_hidden;
  std::vector<int> rldhp_decoder_hidden;
  double rldhp_phi = 0;
  double rldhp_dropout = 0;  // the encoders', training only
  double rldhp_lr = 0;
  double rldhp_weight_decay = 0;
  int rldhp_batch = 0;  // labels per minibatch; <= 0 means full batch
  int rldhp_epochs = 0;
};
// Every key is required; throws prec::Error naming the key and the file.
RewardModelsConfig rewardModelsConfigFrom(const ConfigSection& section);

// Everything a reward model may be built from: its own section, and PREC's reward_heads:, em:
// and baselines: sections (Pooled and Indiv use PREC's head architecture; PREC(K) all three),
// and spr: (PREC-noSPR's encoder takes the SPR encoder's shape).
struct RewardModelConfig {
  RewardModelsConfig models;
  ClusteringConfig clustering;
  SprConfig spr;
};
// Reads the reward_models:, reward_heads:, em:, baselines: and spr: sections of a run config.
RewardModelConfig rewardModelConfigFrom(const Config& config);

}  // namespace prec::learning
