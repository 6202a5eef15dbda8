# PREC+ variant (docs/results-clustering.md, "What the SPR features carry of phi"): each step's
# z-scored (s, a) and their squares beside the SPR features, as input of the linear fits and
# the heads, instead of paper.yaml's SPR features alone.
base: ../paper.yaml
prec_plus: {features: spr+input-moments}
