# Private parameters of prec_sim/scripted_users_node (load inside the <node> tag). Values below
# are the defaults the node uses when a key is absent. docs/users.md has the full reference.

# Where the labels come from: either sample them in the node from a pool (same code and seeds
# as `prec users sample`) ...
pool: ""                 # trajectory pool (HDF5); the collector's ~segment_pool must be the same file
dist: three_groups       # two_groups | three_groups | edge | random
users: 30                # N
labels_per_user: 50      # M (distinct segments per user)
noise: 0                 # 0 | 1 | 2 (paper.yaml noise: levels)
seed: 0
eta: 0.5                 # label threshold
config_dir: ""           # folder with descriptors.yaml, users.yaml, paper.yaml (required; the launch files pass config/)
# ... or replay a label file made by `prec users sample` (takes precedence when set).
labels_file: ""

# How they are sent.
transport: topic         # topic: publish `labels`, settle on `label_acks`; service: call `submit_labels`
rate: 0.0                # labels per second; 0 = as fast as acks allow (at most `window` in flight)
window: 200              # most labels sent but not yet acked
resend_after: 1.0        # s: a label without an ack by then is sent again (same label_id)
tick: 0.01               # s between send rounds
wait_for_collector: true # hold the stream until the collector subscribes (resends cover it otherwise)
label_prefix: ""         # label_id = <prefix>-<row>; "" = scripted-<env>-<dist>-n<noise>-s<seed>
