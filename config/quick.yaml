# Demo scale: same method as paper.yaml, smaller budgets so `make demo` ends in minutes.
base: paper.yaml
spr: {epochs: 5}
iql: {steps: 5000}
