# Table 2's Hopper cell: PREC(K) against its ablations PREC-noSPR(K), PREC-noLeaky(K) and
# PREC-noBoth(K) at K = 2, 3 and 5 (the table averages each row over the three K), at
# figure2_hopper.yaml's budget: the oracle, preference seed 0, 30 users x 50 labels, every
# method at config/paper.yaml's settings except IQL (3,000 steps instead of 100,000), each
# reward served by its last IQL step's policy. Run it into figure2_hopper's folder
# (--out results/suites/figure2_hopper) so the PREC(K) jobs of that cell are shared.
# Paths are relative to this file.
suite:
  config: ../paper.yaml
  overrides: {}
  descriptors: ../descriptors.yaml
  users: ../users.yaml
  pools: ../../data/pools/{env}.h5
  stage_costs: stage_costs.yaml
  methods: [PREC(2), PREC-noSPR(2), PREC-noLeaky(2), PREC-noBoth(2),
            PREC(3), PREC-noSPR(3), PREC-noLeaky(3), PREC-noBoth(3),
            PREC(5), PREC-noSPR(5), PREC-noLeaky(5), PREC-noBoth(5)]
  envs: [hopper]
  dists: [three_groups]
  seeds: [0]
  noise: [0]
  labels_per_user: {hopper: [50]}
  iql_steps: [3000]
  workers: 2
