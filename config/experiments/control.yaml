# Probe control (docs/learning.md, "Probe: more head training"): exactly config/quick.yaml,
# re-run in a fresh output dir to check the Table 1 PREC runs reproduce.
base: ../quick.yaml
