preferences:
  two_groups:
    - [0.70, 0.15, 0.15]
    - [0.15, 0.15, 0.70]
  three_groups:
    - [0.70, 0.15, 0.15]
    - [0.15, 0.70, 0.15]
    - [0.15, 0.15, 0.70]
  concentration: 60.0
  edge_width: 0.10
