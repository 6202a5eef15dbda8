# Probe (docs/results-clustering.md, "Probes"): 3x the head epochs of quick.yaml.
# 18 init epochs + 8 iterations x 9 epochs = 90 epochs (~540 AdamW steps at 6 steps/epoch),
# vs 6 + 8 x 3 = 30 (~180 steps). Everything else as quick.yaml (paper heads, nu, batch).
base: ../quick.yaml
em: {init_epochs: 18, epochs_per_iteration: 9}
