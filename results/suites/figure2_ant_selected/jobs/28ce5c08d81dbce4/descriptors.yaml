descriptors:
  eps: 1.0e-3
  hopper:
    rate_tau: 0.03
    energy: {center: -0.26939, scale: 0.29153}
    posture: {center: -2.8645, scale: 0.25517}
    gait: {center: -3.7275, scale: 0.26791}
  walker2d:
    rate_tau: 0.03
    energy: {center: 0.34415, scale: 0.31334}
    posture: {center: -1.6133, scale: 0.34089}
    gait: {center: -2.4877, scale: 0.22563}
  halfcheetah:
    rate_tau: 0.1
    target_speed: 3.964
    posture: {center: -0.24039, scale: 0.61097}
    direction: {center: -2.4076, scale: 1.0523}
    speed: {center: 0.57142, scale: 0.38582}
  ant:
    rate_tau: 0.1
    target_speed: 0.95942
    posture: {center: -0.3638, scale: 0.63952}
    direction: {center: -2.6039, scale: 1.0854}
    speed: {center: 0.027056, scale: 0.45652}
