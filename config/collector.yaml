# Private parameters of prec_server/collector_node, read by data::collectorConfigFrom. Every key
# is required: load this file inside the <node> tag, then override keys with <param>.
# segment_pool has no usable default (the node refuses to start while it is empty).

# SQLite label store (WAL, synchronous=FULL), created on first use; relative to $ROS_HOME under roslaunch.
db_path: prec_labels.db
# Trajectory pool (HDF5, docs/data-formats.md) whose segments users label: segment_id "<j>" is row j.
segment_pool: ""
# Expected env of the pool (hopper | walker2d | halfcheetah | ant); "" accepts the pool's env.
env: ""
# Topic labels are committed in one durable batch of at most this many labels ...
batch_max_labels: 1000
# ... or of whatever arrived within this many ms (>= 1); a label's ack follows its commit.
batch_max_latency_ms: 20
# Queue of `labels` and `label_acks`; roscpp drops labels beyond it unacked, so keep it above the largest burst.
queue_size: 100000
# Period (s) of the latched collector_stats topic; republished only when the counts changed.
stats_period: 0.5
