# One good/bad judgement of one user on one segment.
std_msgs/Header header
string label_id        # idempotency key: a label replayed with the same id is stored once
string user_id         # 1-64 characters of [A-Za-z0-9_.-]
string segment_id      # id in the registered segment pool (ignored when has_segment)
float32 value          # 0 = bad, 0.5 = unsure, 1 = good
bool has_segment       # true: the segment below is stored inline with the label
Segment segment        # inline segment for segments that are not in the registered pool
