# The collector's answer to one PreferenceLabel, sent only after the commit is durable.
uint8 STORED=0
uint8 DUPLICATE=1
uint8 REJECTED=2
string label_id
uint8 status           # STORED | DUPLICATE | REJECTED
string reason          # why it was rejected, naming the field and the value ("" otherwise)
