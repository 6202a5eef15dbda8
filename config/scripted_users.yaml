# Private parameters of prec_sim/scripted_users_node, read by users::scriptedUsersConfigFrom.
# Every key is required: load this file inside the <node> tag, then override keys with <param>.
# docs/users.md has the full reference.

# Where the labels come from: either sample them in the node from a pool (same code and seeds
# as `prec users sample`) ...
pool: ""                 # trajectory pool (HDF5); the collector's ~segment_pool must be the same file
dist: three_groups       # two_groups | three_groups | edge | random
users: 30                # N
labels_per_user: 50      # M (distinct segments per user)
noise: 0                 # 0 | 1 | 2 (paper.yaml noise: levels)
seed: 0                  # seed of the sampled users and labels
eta: 0.5                 # label threshold
config_dir: ""           # folder with descriptors.yaml, users.yaml, paper.yaml (required; the launch files pass config/)
# ... or replay a label file made by `prec users sample` (takes precedence when set).
labels_file: ""          # HDF5 label file; when set, pool and the sampling keys above are unused

# How they are sent.
transport: topic         # topic: publish `labels`, settle on `label_acks`; service: call `submit_labels`
rate: 0.0                # labels per second; 0 = as fast as acks allow (at most `window` in flight)
window: 200              # most labels sent but not yet acked
resend_after: 1.0        # s: a label without an ack by then is sent again (same label_id)
tick: 0.01               # s between send rounds
wait_for_collector: true # hold the stream until the collector subscribes (resends cover it otherwise)
label_prefix: ""         # label_id = <prefix>-<row>; "" = scripted-<env>-<dist>-n<noise>-s<seed>
