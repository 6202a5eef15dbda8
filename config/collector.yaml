# Private parameters of prec_server/collector_node (load with <rosparam ns="collector" ...> or
# inside the <node> tag). Every key is optional except segment_pool; the values below are the
# defaults the node uses when a key is absent.

# SQLite file of the label store (WAL mode, synchronous=FULL). Relative paths are relative to
# the node's working directory ($ROS_HOME under roslaunch). Created on first use.
db_path: prec_labels.db
# Trajectory pool (HDF5, docs/data-formats.md) whose segments users label: segment_id "<j>" is
# row j of its segments/start. Its root attrs env/obs_dim/act_dim check inline segments.
# Required: the node refuses to start without it.
segment_pool: ""
# Expected env of the pool (hopper | walker2d | halfcheetah | ant); "" accepts the pool's env.
# A mismatch stops the node at start-up instead of storing labels against the wrong robot.
env: ""
# Topic labels are gathered into one durable commit of at most this many labels ...
batch_max_labels: 1000
# ... or whatever arrived within this many milliseconds, whichever comes first. Acks for a
# topic label are published only after its batch is committed.
batch_max_latency_ms: 20
# Subscriber queue of `labels` and publisher queue of `label_acks`. Labels beyond it are
# dropped by roscpp before the collector sees them (no ack), so keep it above the largest burst.
queue_size: 100000
# Period (s) of the latched collector_stats topic; it is republished only when counts changed.
stats_period: 0.5
