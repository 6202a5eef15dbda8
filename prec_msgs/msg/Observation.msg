# One simulation step of the sim node.
std_msgs/Header header
string env
uint64 episode             # episode counter, increments on reset
uint32 step                # step within the episode
float32[] observation      # the env's observation vector
float32[] action           # the action that produced this observation
float64 reward
bool terminated            # the robot's health rule ended the episode
bool truncated             # the 1000-step limit ended the episode
