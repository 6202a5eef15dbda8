# The seed paper's exact hyperparameters (PREC, appendix "Implementation Details").
# Read by the `prec` CLI (yaml-cpp) and by the nodes (rosparam). quick.yaml and ci.yaml
# override the scale only; every key is documented here with its paper value.
spr:
  hidden: [256, 256]      # encoder hidden widths, ReLU + dropout after each
  latent: 128             # encoder output z
  dropout: 0.1            # encoder dropout
  lr: 3.0e-4              # AdamW learning rate
  weight_decay: 1.0e-4    # AdamW decoupled weight decay
  predictor_hidden: 256   # ours: the seed does not give the predictor's width (z -> 256 -> obs)
  batch: 1024
  epochs: 20
  seed: 0
reward_heads:
  ensemble: 3             # MLPs per cluster; the reward is the mean logit
  hidden: [128, 128]      # 128 -> 128 -> 128 -> 1
  dropout: 0.1
  lr: 3.0e-4
  weight_decay: 1.0e-5
  batch: 256              # per minibatch: labels (aggregate none) or distinct segments (segments)
  aggregate: none         # ours: none = one pass per label, as the seed | segments = one per distinct segment, labels summed (docs/learning.md)
em:
  nu: 0.05                # leak coefficient
  init_epochs: 6          # head epochs at initialisation
  iterations: 8           # (E-step, M-step) rounds
  epochs_per_iteration: 3
  seed: 0
  init: K-Means           # ours: clustering method giving the initial z (docs/learning.md)
  empty_clusters: reassign  # ours: keep | reassign (docs/learning.md)
baselines:                # ours: the seed gives no baseline settings (docs/learning.md)
  kmeans_restarts: 10     # k-means++ restarts (scikit-learn n_init)
  logreg_l2: 1.0          # W-K-Means (Axis): l2 on w (scikit-learn C = 1)
  mlp_hidden: [64, 64]    # MLP baseline: per-user MLP on segment-mean SPR features
  mlp_epochs: 200         # full-batch AdamW steps per user
  mlp_lr: 1.0e-3
  mlp_weight_decay: 1.0e-4
prec_plus:                # ours, beyond the seed: PREC+, PREC with our changes (docs/learning.md, "PREC+")
  init: linear-fit        # ours, beyond the seed: initial z from per-user logistic fits on segment-mean SPR features + k-means | a baseline's name
  init_l2: 1.0            # ours, beyond the seed: l2 on each user's linear-fit weights (standardised features; bias unpenalised)
  lr: 1.0e-3              # ours, beyond the seed: heads' AdamW learning rate (PREC: reward_heads.lr)
  batch: 256              # ours, beyond the seed: heads' minibatch (PREC: reward_heads.batch)
  restarts: 1             # ours, beyond the seed: independent fits, the highest final leaky ELBO kept
  features: spr           # ours, beyond the seed: spr | spr+input-moments (each step's z-scored (s, a) and their squares beside the SPR features, for the linear fits and the heads) | spr+input-moments+step-differences (and each step's squared change of those from the previous step)
reward_models:            # ours: the welfare baselines' reward models; the seed gives no settings (docs/reward-models.md)
  # Pooled: one reward_heads: ensemble on every label
  pooled_epochs: 30       # PREC's head epochs: em.init_epochs + em.iterations x em.epochs_per_iteration
  # Indiv: one reward_heads: ensemble per user, on that user's labels alone
  indiv_epochs: 200       # per user; a user's 50 labels fit one minibatch, so one AdamW step each
  # IdEmb: an MLP on [z-scored (s, a); learnable identity embedding of the user]
  idemb_embedding_dim: 8
  idemb_embedding_init_std: 0.1
  idemb_embedding_lr: 1.0e-2  # AdamW on the embeddings (no decay): an identity vector sees few labels per step
  idemb_hidden: [128, 128]
  idemb_dropout: 0.1
  idemb_lr: 3.0e-4
  idemb_weight_decay: 1.0e-5  # on the network, not on the embeddings
  idemb_batch: 256        # labels per minibatch
  idemb_epochs: 100
  idemb_new_user_epochs: 200  # embedding-only full-batch steps for a user added after fitting
  # VPL: a set encoder of a user's (segment, label) pairs -> N(mu, sigma^2) over z; reward on [features; z]
  vpl_latent: 8
  vpl_encoder_hidden: [64, 64]
  vpl_hidden: [128, 128]  # the reward decoder, as reward_heads:
  vpl_dropout: 0.1        # the reward decoder's
  vpl_kl_weight: 1.0      # 1 = the negative ELBO per label exactly
  vpl_lr: 1.0e-3
  vpl_weight_decay: 1.0e-5
  vpl_users_per_batch: 4
  vpl_epochs: 100
  # RLDHP: per-step encoder -> N(mu, sigma^2), decoder -> reward; KL to N(0, I) weighted phi
  rldhp_ensemble: 3
  rldhp_latent: 16
  rldhp_encoder_hidden: [128, 128]
  rldhp_decoder_hidden: [64]
  rldhp_phi: 0.1          # weight of the mean per-step KL against the mean per-label BCE (docs/reward-models.md)
  rldhp_dropout: 0.1      # the encoders'
  rldhp_lr: 3.0e-4
  rldhp_weight_decay: 1.0e-5
  rldhp_batch: 256        # labels per minibatch
  rldhp_epochs: 30
iql:
  steps: 100000
  batch: 256
  lr: 3.0e-4
  gamma: 0.99
  expectile: 0.7          # tau
  temperature: 3.0        # AWR beta
  weight_clip: 100.0
  polyak: 0.005
  hidden: [256, 256, 256] # actor, twin Q and V
  seed: 0                 # ours: network init and minibatch streams
  checkpoint_every: 5000  # ours: steps between training checkpoints (0 = none)
  actor_lr_schedule: cosine  # cosine (to 0 over steps, as the IQL reference) | constant
  normalize_states: true  # ours: z-score states with the pool mean/std (docs/iql.md)
  reward_scaling: nonnegative_return_range  # r - min(r), then 1000 / (max - min episode return) (docs/iql.md) | return_range | standardize | none
  log_std_min: -5.0       # clamp of the actor's log std (docs/iql.md)
  log_std_max: 2.0
snapshot_selection:       # ours: which IQL snapshot a cluster serves (docs/iql.md, "Snapshot selection")
  every: 5000             # steps between candidates (the last step is one too); 0 = the last step's policy, as the seed
  episodes: 20            # sim episodes per candidate; the fewest falls wins, the later step among equals
  seed: 1000              # episode e resets with deriveSeed(seed, e): apart from gate.rollout_seed's episodes
  max_steps: 1000         # step budget per episode (0 = the env's time limit)
data:                     # scripted users of the clustering experiment (pools: config/pools.yaml)
  users: 30
  labels_per_user: 50     # clustering; welfare uses 50 (hopper, walker2d) or 100 (halfcheetah, ant)
  eta: 0.5                # label threshold on w . phi
noise:
  # one of the five types is drawn uniformly per label
  level1: {beta: 1.0, myopic: 0.90, mistake: 0.10, skip: 0.10, equal: 0.10}
  level2: {beta: 0.5, myopic: 0.85, mistake: 0.20, skip: 0.25, equal: 0.20}
eval:
  rollout_episodes: 20
  segment_length: 50
  egalitarian_fraction: 0.3
  ks: [2, 3, 5]
gate:                     # ours: the validation gate a policy must pass to be deployed (docs/deploy.md)
  rollout_episodes: 20    # seeded sim episodes per policy (the paper's evaluation count)
  rollout_max_steps: 1000 # step budget per episode (the env's time limit)
  rollout_seed: 0         # episode e resets with deriveSeed(rollout_seed, e); same for every cluster
  max_termination_rate: 0.2   # at most this share of the episodes may end in a fall
  min_heldout_accuracy: 0.6   # the head's sign accuracy on its users' held-out 0/1 labels
  heldout_share: 0.2      # share of each user's labels kept out of training for that check
  reward_margin: 0.0      # learned reward per step on its own rollouts minus the pool mean, at least
deploy:                   # ours: signed policy bundles (docs/deploy.md)
  # Paths are relative to the working directory, or absolute. `prec keys generate --out DIR`
  # writes DIR/prec_signing.key and DIR/prec_signing.pub.
  signing_key: results/demo/keys/prec_signing.key
  public_keys: [results/demo/keys/prec_signing.pub]
  # drop | keep: what the deployer does with a cluster that ended EM with no users (drop: not
  # bundled, not served; keep: bundled and validated like the others). Not em.empty_clusters,
  # which is what EM itself does with such a cluster while fitting.
  empty_clusters: drop
  # withhold | include: what the deployer does with a cluster whose policy failed the gate
  # (withhold: the bundle carries no policy for it and the server assigns its users but serves
  # them nothing, saying why; include: the policy is bundled, so the bundle is refused).
  failed_clusters: withhold
