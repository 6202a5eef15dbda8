# figure2_hopper.yaml with snapshot selection: Hopper, the oracle (noise 0), preference seed 0,
# the paper's 30 users x 50 labels and every method at the paper's settings (config/paper.yaml)
# except IQL, which runs 3,000 steps instead of 100,000, and each policy is the snapshot, of six
# taken every 500 steps, that fell least on 10 selection episodes (the latest among equals;
# docs/suite.md). Indiv, IdEmb and VPL train one policy per user (30 a job).
# Paths are relative to this file.
suite:
  config: ../paper.yaml
  overrides: {snapshot_selection: {every: 500, episodes: 10}}
  descriptors: ../descriptors.yaml
  users: ../users.yaml
  pools: ../../data/pools/{env}.h5
  stage_costs: stage_costs.yaml
  methods: [Pooled, RLDHP, PREC(2), PREC(3), PREC(5), Indiv, IdEmb, VPL]
  envs: [hopper]
  dists: [three_groups]
  seeds: [0]
  noise: [0]
  labels_per_user: {hopper: [50]}
  iql_steps: [3000]
  workers: 2
