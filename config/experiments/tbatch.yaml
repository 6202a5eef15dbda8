# Probe: the seed's head "batch size 256" read as 256 labelled transitions (5 segments of 50
# steps) rather than 256 labels; everything else as quick.yaml (docs/results-clustering.md, "Probes").
base: ../quick.yaml
reward_heads: {batch: 5}
