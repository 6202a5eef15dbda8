# The label-budget appendix on Hopper, the oracle (noise 0), preference seed 0: Pooled and
# PREC(3) with 10, 20, 50, 100, 200 and 500 labels per user, at the budget of
# figure2_hopper_selected.yaml (IQL 3,000 steps, the snapshot of six every 500 steps that fell
# least on 10 selection episodes). Run into that suite's directory, its 50-label jobs are the
# same jobs and are not redone:
#   prec suite run config/suites/label_budget_hopper_selected.yaml \
#       --out results/suites/figure2_hopper_selected
# Indiv (30 policies a job) and noise 1-2 are not in it. Paths are relative to this file.
suite:
  config: ../paper.yaml
  overrides: {snapshot_selection: {every: 500, episodes: 10}}
  descriptors: ../descriptors.yaml
  users: ../users.yaml
  pools: ../../data/pools/{env}.h5
  stage_costs: stage_costs.yaml
  methods: [Pooled, PREC(3)]
  envs: [hopper]
  dists: [three_groups]
  seeds: [0]
  noise: [0]
  labels_per_user: {hopper: [10, 20, 50, 100, 200, 500]}
  iql_steps: [3000]
  workers: 1
