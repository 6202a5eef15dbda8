# The K validated policies of one learner run (published latched).
std_msgs/Header header
string run_id
string env
uint32 k
PolicyArtifact[] policies
