# Which cluster policy serves each user.
std_msgs/Header header
string run_id
uint32 k                   # number of clusters
string[] user_ids
uint32[] clusters          # cluster of each user, in [0, k)
float32[] responsibilities # N*k row-major: gamma_ik of the last E-step
