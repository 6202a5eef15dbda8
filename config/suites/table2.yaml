# The PREC paper's Table 2, the ablations of PREC: PREC(K) against PREC-noSPR(K) (an encoder of
# the raw (s, a) trained with the heads instead of the frozen SPR encoder), PREC-noLeaky(K)
# (nu = 0, hard EM) and PREC-noBoth(K), at K = 2, 3 and 5 (the table averages each row's
# welfare over the three K). The four robots, three_groups, preference seed 0, the oracle
# (noise 0), the paper's 30 users x 50 labels on Hopper and Walker2d and x 100 on HalfCheetah
# and Ant, every method at the paper's settings (config/paper.yaml) except IQL, which runs
# 3,000 steps instead of 100,000 (as figure2_hopper.yaml). `prec suite plan` prints what this
# costs. Paths are relative to this file.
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
  envs: [hopper, walker2d, halfcheetah, ant]
  dists: [three_groups]
  seeds: [0]
  noise: [0]
  labels_per_user: {hopper: [50], walker2d: [50], halfcheetah: [100], ant: [100]}
  iql_steps: [3000]
  workers: 2
