# Probe: quick.yaml with empty clusters left to the leaky M-step (no reassignment), so PREC may
# use fewer than K clusters (docs/learning.md, probe 2).
base: ../quick.yaml
em: {empty_clusters: keep}
