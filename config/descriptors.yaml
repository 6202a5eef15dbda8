# Descriptor constants phi_e(tau) (src/users/descriptors.h, formulas in docs/users.md).
# phi_k = 1 / (1 + exp((log(eps + raw_k) - center) / scale)); every raw_k is "lower is better".
# center/scale are fitted on the env's pool by `prec users calibrate --pool FILE`
# (center = median of log(eps + raw), scale = its 5th-95th range / (2 ln 9)).
descriptors:
  eps: 1.0e-3
  hopper:
    rate_tau: 0.03
    energy: {center: -0.31166, scale: 0.47858}
    posture: {center: -2.4415, scale: 0.29531}
    gait: {center: -3.39, scale: 0.36826}
  walker2d:
    rate_tau: 0.03
    energy: {center: 0.35358, scale: 0.40593}
    posture: {center: -1.568, scale: 0.4194}
    gait: {center: -2.4677, scale: 0.22962}
  halfcheetah:
    rate_tau: 0.1
    target_speed: 3.0
    posture: {center: -1.0, scale: 1.0}
    direction: {center: -2.0, scale: 1.0}
    speed: {center: 0.5, scale: 1.0}
  ant:
    rate_tau: 0.1
    target_speed: 1.0
    posture: {center: -1.0, scale: 1.0}
    direction: {center: -2.0, scale: 1.0}
    speed: {center: 0.0, scale: 1.0}
