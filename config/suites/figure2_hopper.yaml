# Figure 2's first cell at a budget that fits one sitting on a 2-core machine: Hopper, the
# oracle (noise 0), preference seed 0, the paper's 30 users x 50 labels and every method at the
# paper's settings (config/paper.yaml) except IQL, which runs 3,000 steps instead of 100,000
# (config/quick.yaml's IQL budget). Each reward is served by the policy of the last IQL step,
# as in the paper; figure2_hopper_selected.yaml is the same cell with snapshot selection. The
# methods are listed cheapest first: Indiv, IdEmb and VPL train one policy per user (30 a job).
# Paths are relative to this file.
suite:
  config: ../paper.yaml
  overrides: {}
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
