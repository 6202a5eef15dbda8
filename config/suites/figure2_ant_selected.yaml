# Figure 2 with snapshot selection (as figure2_hopper_selected.yaml): Ant, the oracle (noise 0), preference seed 0,
# the paper's 30 users x 100 labels and every method at the paper's settings (config/paper.yaml)
# except IQL, which runs 3,000 steps instead of 100,000, and each policy is the snapshot, of six
# taken every 500 steps, that fell least on 10 selection episodes (the latest among equals;
# docs/suite.md). The per-user methods (30 policies a job) are left out: their CPU time is
# five times the others'.
# Paths are relative to this file.
suite:
  config: ../paper.yaml
  overrides: {snapshot_selection: {every: 500, episodes: 10}}
  descriptors: ../descriptors.yaml
  users: ../users.yaml
  pools: ../../data/pools/{env}.h5
  stage_costs: stage_costs.yaml
  methods: [Pooled, RLDHP, PREC(2), PREC(3), PREC(5)]
  envs: [ant]
  dists: [three_groups]
  seeds: [0]
  noise: [0]
  labels_per_user: {ant: [100]}
  iql_steps: [3000]
  workers: 2
