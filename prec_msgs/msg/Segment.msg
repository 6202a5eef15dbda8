# A trajectory segment a user is shown. Arrays are row-major: step t occupies
# states[t*state_dim : (t+1)*state_dim].
string segment_id      # id in the registered segment pool ("" for an unregistered segment)
string env             # hopper | walker2d | halfcheetah | ant
uint32 length          # number of steps T (50 in the paper)
uint32 state_dim       # must equal the env's observation size
uint32 action_dim      # must equal the env's action size
float32[] states       # T*state_dim, finite
float32[] actions      # T*action_dim, finite
float32[] next_states  # T*state_dim, or empty when not known
