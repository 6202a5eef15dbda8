# Scripted users (src/users, docs/users.md): preference distributions on the 2-simplex.
# Read by `prec users sample` and the scripted_users node. Noise levels and eta are in
# paper.yaml (noise:, data.eta); descriptor constants in descriptors.yaml.
preferences:
  # Group centres (feature order as phi_e: hopper/walker2d [energy, posture, gait],
  # halfcheetah/ant [posture, direction, speed]); user i joins group i mod G.
  two_groups:
    - [0.70, 0.15, 0.15]
    - [0.15, 0.15, 0.70]
  three_groups:
    - [0.70, 0.15, 0.15]
    - [0.15, 0.70, 0.15]
    - [0.15, 0.15, 0.70]
  concentration: 60.0   # w_i ~ Dirichlet(concentration * centre): larger = tighter groups
  edge_width: 0.10      # edge: the third feature's weight is U(0, edge_width)
