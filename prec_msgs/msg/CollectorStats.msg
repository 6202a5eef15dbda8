# Latched summary of what the collector holds.
time stamp
uint64 stored_total        # labels in the store
uint64 duplicates_total    # duplicates seen since start
uint64 rejected_total      # rejects since start
string[] user_ids          # users with stored labels
uint64[] user_label_counts # stored labels per user, aligned with user_ids
string[] reject_reasons    # reject reason codes (the field that failed), e.g. "user_id"
uint64[] reject_counts     # aligned with reject_reasons
