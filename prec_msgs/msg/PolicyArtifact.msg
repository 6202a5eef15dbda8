# One cluster's deployable policy.
uint32 cluster
string format_version      # version of the policy weight format
uint8[] weights            # serialised policy weights
string sha256              # hex sha256 of weights
bool validated             # passed the validation gate
string validation_summary  # JSON: returns, health checks, thresholds
