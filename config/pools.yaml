# Behaviour generators for `prec pool generate` (docs/pools.md explains every term).
# Per env: the planner cost weights (shared by medium and expert), the torso height below
# which the height term applies, and per tier the MPPI budget, the ranges the per-episode
# style is drawn from (speed m/s, lean rad, ctrl/smooth scales log-uniform) and the std of
# the noise added to executed actions. max_tilt > 0 makes the planner treat a larger tilt
# as a fall (halfcheetah otherwise flips onto its back and stays there). Horizons are in env steps (dt 0.008 for hopper and
# walker2d, 0.05 for halfcheetah and ant); substeps/euler set the coarser planning model.
# prior (optional, per tier): a linear policy (data/priors/, made by `prec prior train`, see
# config/priors.yaml) that every rollout runs in closed loop; the knots are then a residual on
# top of it, multiplied by planner.residual_decay (required with a prior, 1 = no decay) each
# env step. Without a prior the knots are the controls. A relative prior path is under the
# project directory: the parent of this file's folder (the checkout, or share/prec when
# installed). weights.max_height and weights.progress are optional (absent = 0 = off).

# Defaults of `prec pool generate` (each has a flag of the same name, with - for _).
generate:
  transitions: 100000
  mix: [1, 2, 2]          # random : medium : expert transitions
  segment_length: 50      # steps per labelled segment
  threads: 2              # planner threads (the pool does not depend on it)
  gzip: 4                 # HDF5 deflate level
hopper:
  weights: {vel: 1.0, lateral: 0.0, height: 5.0, upright: 10.0, ctrl: 0.01, smooth: 0.02, fall_penalty: 100.0, max_tilt: 0.0}
  target_height: 1.1
  medium:
    prior: data/priors/hopper.medium.yaml
    planner: {horizon: 30, knots: 4, samples: 8, noise: 0.05, temperature: 0.0, substeps: 2, euler: 1, residual_decay: 0.5}
    speed: [1.0, 2.0]
    lean: [-0.05, 0.05]
    ctrl_scale: [0.3, 3.0]
    smooth_scale: [0.3, 3.0]
    action_noise: 0.1
  expert:
    prior: data/priors/hopper.yaml
    planner: {horizon: 30, knots: 4, samples: 8, noise: 0.03, temperature: 0.0, substeps: 2, euler: 1, residual_decay: 0.5}
    speed: [1.6, 2.6]
    lean: [-0.05, 0.05]
    ctrl_scale: [0.3, 3.0]
    smooth_scale: [0.3, 3.0]
    action_noise: 0.0
walker2d:
  weights: {vel: 1.0, lateral: 0.0, height: 20.0, upright: 10.0, ctrl: 0.01, smooth: 0.02, fall_penalty: 50.0, max_tilt: 0.0}
  target_height: 1.2
  medium:
    planner: {horizon: 40, knots: 4, samples: 8, noise: 0.4, temperature: 0.0, substeps: 2, euler: 1}
    speed: [1.0, 2.0]
    lean: [-0.2, 0.2]
    ctrl_scale: [0.3, 3.0]
    smooth_scale: [0.3, 3.0]
    action_noise: 0.1
  expert:
    planner: {horizon: 50, knots: 5, samples: 24, noise: 0.4, temperature: 0.0, substeps: 2, euler: 1}
    speed: [2.0, 3.0]
    lean: [-0.2, 0.2]
    ctrl_scale: [0.3, 3.0]
    smooth_scale: [0.3, 3.0]
    action_noise: 0.0
halfcheetah:
  weights: {vel: 1.0, lateral: 0.0, height: 0.0, upright: 5.0, ctrl: 0.05, smooth: 0.02, fall_penalty: 100.0, max_tilt: 0.8}
  target_height: 0.0
  medium:
    planner: {horizon: 12, knots: 6, samples: 24, noise: 1.0, temperature: 0.0, substeps: 5, euler: 1}
    speed: [5.0, 9.0]
    lean: [-0.1, 0.1]
    ctrl_scale: [0.3, 3.0]
    smooth_scale: [0.3, 3.0]
    action_noise: 0.1
  expert:
    prior: data/priors/halfcheetah.yaml
    planner: {horizon: 12, knots: 6, samples: 8, noise: 0.1, temperature: 0.0, substeps: 5, euler: 1, residual_decay: 0.5}
    speed: [8.0, 12.0]
    lean: [-0.1, 0.1]
    ctrl_scale: [0.3, 3.0]
    smooth_scale: [0.3, 3.0]
    action_noise: 0.0
ant:
  weights: {vel: 1.0, lateral: 0.5, height: 5.0, upright: 20.0, ctrl: 0.5, smooth: 0.05, fall_penalty: 100.0, max_tilt: 0.3, max_height: 0.9}
  target_height: 0.5
  medium:
    planner: {horizon: 12, knots: 5, samples: 16, noise: 0.3, temperature: 0.0, substeps: 3, euler: 1}
    speed: [1.0, 1.6]
    lean: [0.0, 0.0]
    ctrl_scale: [0.3, 3.0]
    smooth_scale: [0.3, 3.0]
    action_noise: 0.1
  expert:
    prior: data/priors/ant.yaml
    planner: {horizon: 12, knots: 4, samples: 8, noise: 0.05, temperature: 0.0, substeps: 3, euler: 1, residual_decay: 0.5}
    speed: [2.0, 3.0]
    lean: [0.0, 0.0]
    ctrl_scale: [0.3, 3.0]
    smooth_scale: [0.3, 3.0]
    action_noise: 0.0
