# A slow Hopper behaviour for `prec pool generate --env hopper --mix 0:1:0 --config THIS`: the
# medium tier's planner without its prior, aiming at 0-0.3 m/s, so episodes start from rest and
# mostly stay near it (24 episodes of 20,000 transitions at seed 7: 15 stand all 1,000 steps).
# Appended to the committed pool (`prec pool merge`), it holds the low-power behaviour the
# energy-efficiency users want and the committed pool lacks (README, "The quick budget").
# Only the medium tier is generated at that mix; expert repeats it because every tier is read.
generate:
  transitions: 20000
  mix: [0, 1, 0]
  segment_length: 50
  threads: 2
  gzip: 4
hopper:
  weights: {vel: 1.0, lateral: 0.0, height: 5.0, upright: 10.0, ctrl: 0.01, smooth: 0.02, fall_penalty: 100.0, max_tilt: 0.0}
  target_height: 1.1
  medium: &slow
    planner: {horizon: 30, knots: 4, samples: 16, noise: 0.3, temperature: 0.0, substeps: 2, euler: 1}
    speed: [0.0, 0.3]
    lean: [-0.05, 0.05]
    ctrl_scale: [0.3, 3.0]
    smooth_scale: [0.3, 3.0]
    action_noise: 0.1
  expert: *slow
