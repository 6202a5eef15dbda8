spr:
  hidden: [256, 256]
  latent: 128
  dropout: 0.1
  lr: 3.0e-4
  weight_decay: 1.0e-4
  predictor_hidden: 256
  batch: 1024
  epochs: 5
  seed: 0
reward_heads:
  ensemble: 3
  hidden: [128, 128]
  dropout: 0.1
  lr: 3.0e-4
  weight_decay: 1.0e-5
  batch: 256
  aggregate: none
em:
  nu: 0.05
  init_epochs: 3
  iterations: 4
  epochs_per_iteration: 2
  seed: 0
  init: K-Means
  empty_clusters: reassign
baselines:
  kmeans_restarts: 10
  logreg_l2: 1.0
  mlp_hidden: [64, 64]
  mlp_epochs: 200
  mlp_lr: 1.0e-3
  mlp_weight_decay: 1.0e-4
prec_plus:
  init: linear-fit
  init_l2: 1.0
  lr: 1.0e-3
  batch: 256
  restarts: 1
reward_models:
  pooled_epochs: 30
  indiv_epochs: 200
  idemb_embedding_dim: 8
  idemb_embedding_init_std: 0.1
  idemb_embedding_lr: 1.0e-2
  idemb_hidden: [128, 128]
  idemb_dropout: 0.1
  idemb_lr: 3.0e-4
  idemb_weight_decay: 1.0e-5
  idemb_batch: 256
  idemb_epochs: 100
  idemb_new_user_epochs: 200
  vpl_latent: 8
  vpl_encoder_hidden: [64, 64]
  vpl_hidden: [128, 128]
  vpl_dropout: 0.1
  vpl_kl_weight: 1.0
  vpl_lr: 1.0e-3
  vpl_weight_decay: 1.0e-5
  vpl_users_per_batch: 4
  vpl_epochs: 100
  rldhp_ensemble: 3
  rldhp_latent: 16
  rldhp_encoder_hidden: [128, 128]
  rldhp_decoder_hidden: [64]
  rldhp_phi: 0.1
  rldhp_dropout: 0.1
  rldhp_lr: 3.0e-4
  rldhp_weight_decay: 1.0e-5
  rldhp_batch: 256
  rldhp_epochs: 30
iql:
  steps: 12000
  batch: 256
  lr: 3.0e-4
  gamma: 0.99
  expectile: 0.7
  temperature: 3.0
  weight_clip: 100.0
  polyak: 0.005
  hidden: [128, 128]
  seed: 0
  checkpoint_every: 5000
  actor_lr_schedule: cosine
  normalize_states: true
  reward_scaling: nonnegative_return_range
  log_std_min: -5.0
  log_std_max: 2.0
snapshot_selection:
  every: 4000
  episodes: 10
  seed: 1000
  max_steps: 1000
data:
  users: 30
  labels_per_user: 50
  eta: 0.5
noise:
  level1: {beta: 1.0, myopic: 0.90, mistake: 0.10, skip: 0.10, equal: 0.10}
  level2: {beta: 0.5, myopic: 0.85, mistake: 0.20, skip: 0.25, equal: 0.20}
eval:
  rollout_episodes: 20
  segment_length: 50
  egalitarian_fraction: 0.3
  ks: [2, 3, 5]
gate:
  rollout_episodes: 20
  rollout_max_steps: 1000
  rollout_seed: 0
  max_termination_rate: 0.2
  min_heldout_accuracy: 0.6
  heldout_share: 0.2
  reward_margin: 0.0
deploy:
  signing_key: /work/main/results/demo/keys/prec_signing.key
  public_keys: [/work/main/results/demo/keys/prec_signing.pub]
  empty_clusters: drop
  failed_clusters: withhold
