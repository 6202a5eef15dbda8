#!/usr/bin/python3
"""Writes the small label bag fixture: PreferenceLabel messages on /labels, as a labelling
front end would send them to the collector.

Content (deterministic): 3 users x 20 valid labels on the tiny fixture pool's 6 segments, with
5 replays of earlier labels (duplicates) and 5 malformed labels, interleaved in time.
Expected after replay into an empty store: 60 stored, 5 duplicates, 5 rejected.

usage: scripts/make_label_bag.py OUT.bag
"""
import copy
import sys

import rosbag
import rospy
from prec_msgs.msg import PreferenceLabel

USERS = ["alice", "bob", "carol"]
PER_USER = 20
N_SEGMENTS = 6
T0 = 1000.0  # bag time must not be 0: rosbag refuses to write at time 0
STEP = 0.01  # s between messages


def label(label_id, user, segment, value):
    m = PreferenceLabel()
    m.label_id, m.user_id, m.segment_id, m.value = label_id, user, segment, value
    return m


def messages():
    out = []
    for i in range(PER_USER):
        for u, user in enumerate(USERS):
            out.append(label("%s-%02d" % (user, i), user, str((i + u) % N_SEGMENTS),
                             [0.0, 0.5, 1.0][(i * 7 + u) % 3]))
    bad = [
        label("bad-user", "no spaces allowed", "1", 1.0),
        label("bad-value", "alice", "1", 0.25),
        label("bad-segment", "bob", "6", 0.0),
        label("bad-nan", "carol", "2", float("nan")),
        label("", "alice", "3", 1.0),
    ]
    for k, j in enumerate((0, 11, 23, 37, 52)):
        dup = out[j]
        out.insert(out.index(dup) + 5, dup)  # a replay, a little after the original
        out.insert(12 * k + 9, bad[k])
    return out


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    msgs = messages()
    with rosbag.Bag(sys.argv[1], "w") as bag:
        for k, m in enumerate(msgs):
            t = rospy.Time.from_sec(T0 + k * STEP)
            stamped = copy.deepcopy(m)  # a replay is its own message with its own stamp
            stamped.header.stamp = t
            bag.write("/labels", stamped, t)
    print("wrote %d messages to %s" % (len(msgs), sys.argv[1]))


if __name__ == "__main__":
    main()
