# Settings of `prec prior train` (ARS V2-t, src/world/ars.h), per env. The step (alpha),
# noise (nu), directions (N) and top (b) are the ARS paper's (Mania et al. 2018, table of
# V2-t hyperparameters) for the same robots; reward_shift removes the alive bonus in training,
# as the paper does, so standing still is not a local optimum. iterations is our budget.
# The trained policies are the planner's priors (config/pools.yaml `prior:`). Committed:
# data/priors/hopper.yaml (these settings), hopper.medium.yaml (--iterations 100),
# halfcheetah.yaml and ant.yaml (these settings). walker2d has
# none: ARS with these and two other settings stayed under ~500 return (docs/results-pools.md), so its
# tiers plan without a prior.
hopper:      {iterations: 400, directions: 8,  top: 4,  step: 0.01,  noise: 0.025, reward_shift: 1.0, max_steps: 1000}
walker2d:    {iterations: 300, directions: 40, top: 30, step: 0.03,  noise: 0.025, reward_shift: 1.0, max_steps: 1000}
halfcheetah: {iterations: 500, directions: 32, top: 4,  step: 0.02,  noise: 0.03,  reward_shift: 0.0, max_steps: 1000}
# ant: not the paper's: with the alive bonus removed and our 0.5 control cost, falling at once
# is the optimum (ARS learned it, return 26 after 90 iterations); with the bonus kept, 16
# directions and 500-step training episodes it learns a gait (D4RL 82 at iteration 200).
ant:         {iterations: 300, directions: 16, top: 8,  step: 0.015, noise: 0.025, reward_shift: 0.0, max_steps: 500}
