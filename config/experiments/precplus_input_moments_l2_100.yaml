# PREC+ variant (docs/results-clustering.md, "What the SPR features carry of phi"): the input
# moments beside the SPR features, with l2 = 100 on each user's linear-fit weights (174 weights
# a user on Walker2d against 40 labels).
base: ../paper.yaml
prec_plus: {features: spr+input-moments, init_l2: 100.0}
