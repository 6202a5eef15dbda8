# PREC+ variant (docs/results-clustering.md, "What the SPR features carry of phi"): the input
# moments and each step's squared change from the previous step beside the SPR features, with
# l2 = 100 on each user's linear-fit weights (197 inputs a step on Walker2d).
base: ../paper.yaml
prec_plus: {features: spr+input-moments+step-differences, init_l2: 100.0}
