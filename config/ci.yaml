# Tiny scale for tests: exercises every code path in seconds.
base: paper.yaml
spr: {epochs: 2, batch: 256}
em: {iterations: 3, init_epochs: 2, epochs_per_iteration: 1}
iql: {steps: 200}
data: {transitions: 3000, users: 6, labels_per_user: 20}
