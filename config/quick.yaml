# Demo scale: same method and the same validation gate as paper.yaml, smaller budgets so
# `make demo` ends in minutes (docs/iql.md has the measured effect of the IQL budget).
base: paper.yaml
spr: {epochs: 5}
em: {init_epochs: 3, iterations: 4, epochs_per_iteration: 2}
iql: {steps: 3000}
snapshot_selection: {every: 250}
