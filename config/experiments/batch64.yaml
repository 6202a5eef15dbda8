# Probe (docs/results-clustering.md, "Probes"): 4x the AdamW steps of quick.yaml at the
# same 30 epochs, by minibatches of 64 labels instead of 256 (24 steps/epoch, ~720 steps in all).
# Departs from the seed's batch 256; everything else as quick.yaml.
base: ../quick.yaml
reward_heads: {batch: 64}
