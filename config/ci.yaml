# Tiny scale for tests: exercises every code path in seconds.
base: paper.yaml
spr: {epochs: 2, batch: 256}
em: {iterations: 3, init_epochs: 2, epochs_per_iteration: 1}
iql: {steps: 200}
snapshot_selection: {every: 100, episodes: 2, max_steps: 100}
data: {users: 6, labels_per_user: 20}
# Test-only gate profile: 200 IQL steps cannot train a policy that passes the deployable
# thresholds of paper.yaml, so the tests exercise every check with thresholds any finite,
# in-bounds policy meets. Never deploy with it.
gate: {rollout_episodes: 2, rollout_max_steps: 100, max_termination_rate: 1.0, min_heldout_accuracy: 0.0, reward_margin: -1.0e9}
