#!/usr/bin/python3
"""Plays the committed label bag (test/fixtures/labels.bag, made by scripts/make_label_bag.py)
with `rosbag play` into a running collector and asserts the stored counts; a second replay
must store nothing new (every valid label is then a duplicate)."""
import os
import sqlite3
import subprocess
import sys
import unittest

import rospy
import rostest
from collector_test_util import remove_db, wait
from prec_msgs.msg import CollectorStats

BAG = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "test", "fixtures",
                   "labels.bag")


class CollectorBag(unittest.TestCase):
    def setUp(self):
        rospy.init_node("collector_bag_test")
        self.stats = None
        rospy.Subscriber("collector_stats", CollectorStats, self.on_stats)
        self.db = rospy.get_param("/collector/db_path")
        wait(lambda: self.stats is not None, 30, "collector_stats")

    def on_stats(self, m):
        self.stats = m

    def tearDown(self):
        remove_db(self.db)

    def seen(self):
        s = self.stats
        return s.stored_total + s.duplicates_total + s.rejected_total

    def play(self):
        # -d: wait after advertising so the collector has subscribed before the first message.
        subprocess.run(["rosbag", "play", "--quiet", "-d", "1", BAG], check=True, timeout=60)

    def test_replay_stores_exact_counts(self):
        self.play()
        wait(lambda: self.seen() == 70, 20, "70 labels counted")
        s = self.stats
        self.assertEqual(s.stored_total, 60)
        self.assertEqual(s.duplicates_total, 5)
        self.assertEqual(s.rejected_total, 5)
        self.assertEqual(dict(zip(s.user_ids, s.user_label_counts)),
                         {"alice": 20, "bob": 20, "carol": 20})
        self.assertEqual(dict(zip(s.reject_reasons, s.reject_counts)),
                         {"user_id": 1, "value": 2, "segment_id": 1, "label_id": 1})
        with sqlite3.connect(self.db) as db:
            self.assertEqual(db.execute("SELECT COUNT(*) FROM labels").fetchone()[0], 60)

        self.play()  # the same bag again: idempotent by label_id
        wait(lambda: self.seen() == 140, 20, "140 labels counted")
        self.assertEqual(self.stats.stored_total, 60)
        self.assertEqual(self.stats.duplicates_total, 5 + 65)
        with sqlite3.connect(self.db) as db:
            self.assertEqual(db.execute("SELECT COUNT(*) FROM labels").fetchone()[0], 60)


if __name__ == "__main__":
    rostest.rosrun("prec_server", "collector_bag", CollectorBag, sys.argv)
