# Private parameters of prec_learning/learner_node (load inside the <node> tag, as
# launch/learner.launch does). Every key must be present; the values below are the defaults.
# Relative paths are relative to the node's working directory ($ROS_HOME under roslaunch), so
# the launch files pass absolute ones.

# Run directories (checkpoints, logs, the signed bundle) are <runs_dir>/<run_id>. A goal whose
# run id names an existing run resumes it from its checkpoints.
runs_dir: runs
# Run config (config/paper.yaml, quick.yaml, ci.yaml) for a goal whose config_path is "".
config: ""
# Inline YAML overrides for a goal whose config_yaml is "", e.g. the signing key:
# "{deploy: {signing_key: /abs/keys/prec_signing.key, public_keys: [/abs/keys/prec_signing.pub]}}"
config_yaml: ""
# Trajectory pool (HDF5) for a goal whose pool_path is "": the collector's segment_pool.
pool: ""
# The collector's SQLite store for a goal whose labels_db is "" (opened read-only).
labels_db: ""
# Most Learn feedback messages per second (the latest progress is sent, the rest dropped).
feedback_rate: 5.0
# Period (s) of the diagnostics message.
diagnostics_period: 1.0
