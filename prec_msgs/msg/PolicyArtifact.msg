# One cluster's deployable policy and the reward heads that define the cluster.
uint32 cluster
string format_version      # version of the policy weight format
string path                # the policy's file in the bundle (as the manifest lists it); "" for a withheld cluster
uint8[] weights            # serialised policy weights
string sha256              # hex sha256 of weights
string head_path           # the cluster's reward-head ensemble file in the bundle
uint8[] head_weights       # serialised head ensemble: the frozen heads of the new-user E-step
string head_sha256         # hex sha256 of head_weights
bool validated             # passed the validation gate
string validation_summary  # JSON: returns, health checks, thresholds
