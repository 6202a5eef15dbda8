# Demo scale: same method and the same validation gate as paper.yaml, smaller budgets so
# `make demo` (Ant) ends in minutes. IQL trades width for steps: 2 x 128 networks run a step
# about five times faster than the paper's 3 x 256, and the policies need the steps (at 3,000
# steps of 3 x 256 IQL is close to behaviour cloning of the pool; docs/iql.md, "The quick
# budget", has the measured runs).
base: paper.yaml
spr: {epochs: 5}
em: {init_epochs: 3, iterations: 4, epochs_per_iteration: 2}
iql: {steps: 12000, hidden: [128, 128]}
snapshot_selection: {every: 4000, episodes: 10}
