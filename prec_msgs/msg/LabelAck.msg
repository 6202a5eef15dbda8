# The collector's answer to one PreferenceLabel, sent only after the commit is durable.
uint8 STORED=0
uint8 DUPLICATE=1
uint8 REJECTED=2           # the label is invalid: sending it again gets the same answer
uint8 RETRY=3              # the store failed (disk full, I/O): nothing stored, send it again
string label_id
uint8 status               # STORED | DUPLICATE | REJECTED | RETRY
string reason              # for people: why it was rejected or not stored, naming the field and the value ("" otherwise)
