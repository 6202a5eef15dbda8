# The ranking check of Figure 2's Hopper cell at the paper's IQL budget: Hopper, the oracle
# (noise 0), preference seed 0, 30 users x 50 labels, config/paper.yaml's settings with IQL at
# its 100,000 steps, and each policy the snapshot, of twenty taken every 5,000 steps, that fell
# least on 20 selection episodes (the selection of the paper-scale PREC(3) run in the README).
# Pooled and RLDHP train one policy a job; the PREC(3) figure at this budget is that run's.
# Paths are relative to this file.
suite:
  config: ../paper.yaml
  overrides: {snapshot_selection: {every: 5000, episodes: 20}}
  descriptors: ../descriptors.yaml
  users: ../users.yaml
  pools: ../../data/pools/{env}.h5
  stage_costs: stage_costs.yaml
  methods: [Pooled, RLDHP]
  envs: [hopper]
  dists: [three_groups]
  seeds: [0]
  noise: [0]
  labels_per_user: {hopper: [50]}
  iql_steps: [100000]
  workers: 2
