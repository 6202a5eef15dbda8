# Probe control (docs/results-clustering.md, "Probes"): exactly config/quick.yaml,
# re-run in a fresh output dir to check the Table 1 PREC runs reproduce.
base: ../quick.yaml
