# CPU seconds (the job thread's CPU time, one BLAS thread) per unit of work of each stage of a
# welfare job, as `prec suite status config/suites/tiny.yaml` printed them after
#   OPENBLAS_NUM_THREADS=1 prec suite run config/suites/tiny.yaml --out /tmp/suite_tiny
# (12 jobs, 2 at once, on a 2-core AVX-512 host shared with other work, load 2.1-2.6).
# The PREC-noSPR, PREC-noLeaky and PREC-noBoth fit figures come from the same fixture jobs at
# K = 2 as suite_ablations_test runs them (it prints them; same host, load 2.0-2.1).
# `prec suite plan` multiplies them by each job's work (docs/suite.md says which figures carry
# over to paper scale: IQL and rollouts do; fit and SPR were measured on 36 labels and 300
# transitions).
stage_costs:
  measured_on: tiny.yaml (fixture pool, ci.yaml, 20 IQL steps), 2-core AVX-512 host
  labels_per_1k_labels: 0.101
  spr_per_epoch_1k_transitions: 0.0774
  fit_per_label_epoch: {Pooled: 8.82e-4, Indiv: 6.91e-4, RLDHP: 1.14e-3, IdEmb: 1.78e-4, VPL: 3.21e-4, PREC: 1.98e-3, PREC-noSPR: 3.45e-3, PREC-noLeaky: 1.88e-3, PREC-noBoth: 3.17e-3}
  relabel_per_1k_transitions: 0.00809
  iql_per_step: 0.0284
  rollout_per_1k_steps: 0.420
