# Probe: quick.yaml with empty clusters left to the leaky M-step (no reassignment), so PREC may
# use fewer than K clusters (docs/results-clustering.md, "Probes").
base: ../quick.yaml
em: {empty_clusters: keep}
