# Private parameters of prec_server/policy_server_node and prec_server/PolicyServerNodelet
# (load with <rosparam command="load" file=".../policy_server.yaml"/> inside the node tag; every
# key is required, a key the server does not know stops it). launch/policy_server.launch loads
# this file and sets the paths.
# Topics (node namespace): subscribes observation (prec_msgs/Observation, from the sim),
# policy_bundle (prec_msgs/PolicyBundle, latched by the learner), cluster_assignment
# (prec_msgs/ClusterAssignment), user_weights (prec_msgs/UserWeights, scripted users' ground
# truth, drawn on the map only); publishes action (prec_msgs/Action), cluster_map
# (visualization_msgs/MarkerArray, latched), /diagnostics. Services assign_user (AssignUser),
# set_active_user (SetActiveUser).

# Bundle directory served at start-up. "" = the last accepted bundle (accepted_bundle_dir).
bundle_dir: ""
# Public keys (prec keys generate) a bundle's signature must verify against, any one of them.
public_keys: [prec_signing.pub]
# Every accepted bundle is copied here, so a restarted server serves it again. A received
# bundle is unpacked next to it (<dir>.incoming) to be verified.
accepted_bundle_dir: policy_server/accepted_bundle
# The trajectory pool users label (the one the bundle was trained on; its sha256 must match
# the manifest's). Segment id "<j>" is row j of its segment index.
pool: data/pools/hopper.h5
# The collector's SQLite label store: assign_user adds a known user's stored labels to the
# ones in the request. "" = only the request's labels.
label_store: ""
# assign_user refuses fewer labels than this, saying how many it has and needs.
min_labels: 3
# Next segments suggested when a request asks for 0.
suggest: 5
# Subscriber queue of observation, publisher queue of action, subscriber queue of
# policy_bundle and cluster_assignment.
observation_queue_size: 10
action_queue_size: 10
bundle_queue_size: 2
# Seconds the observation thread busy-polls for the next observation before it sleeps. 0 sleeps
# at once (no CPU spent waiting); a closed loop with the sim in lockstep sets about 1 ms, which
# saves a thread wake-up per step (docs/world.md, "Lockstep").
observation_poll: 0.0
# true: answer each observation on the thread that delivers it (the sim's own thread in one
# nodelet manager, roscpp's network thread between processes), with no observation thread and
# no wake-up per step; for a sim in lockstep (closed_loop.launch). The policy's act() then runs
# on that thread, so a free-running sim steps slower by it. Ignores observation_poll.
observation_inline: false
# Seconds between /diagnostics updates.
diagnostics_period: 1.0
# Upper edges (microseconds) of the observation -> action latency histogram in diagnostics.
latency_buckets_us: [10, 20, 50, 100, 200, 500, 1000, 5000]
# cluster_map: frame of the markers, metres per map unit (the simplex has side 1), height of
# the map plane and sphere diameter (m). The map sits beside the robot, in the world frame.
map_frame: world
map_scale: 3.0
map_height: 1.5
sphere_diameter: 0.1
