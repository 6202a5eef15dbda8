#!/usr/bin/python3
"""The scripted-users node and the collector together store exactly N x M labels: every user
has M stored labels, nothing more arrives after the stream settles (resends are idempotent),
and the latched user_weights topic carries N rows on the 2-simplex."""
import time
import unittest

import rospy
import rostest
from prec_msgs.msg import CollectorStats, UserWeights


class ScriptedUsersCollector(unittest.TestCase):
    def setUp(self):
        self.n = rospy.get_param("~users")
        self.m = rospy.get_param("~labels_per_user")
        self.stats = None
        self.weights = None
        rospy.Subscriber("collector_stats", CollectorStats, self.on_stats)
        rospy.Subscriber("user_weights", UserWeights, self.on_weights)

    def on_stats(self, msg):
        self.stats = msg

    def on_weights(self, msg):
        self.weights = msg

    def wait_for(self, pred, timeout):
        end = time.time() + timeout
        while time.time() < end and not rospy.is_shutdown():
            if pred():
                return True
            time.sleep(0.05)
        return pred()

    def test_stores_exactly_n_times_m(self):
        want = self.n * self.m
        self.assertTrue(self.wait_for(lambda: self.stats and self.stats.stored_total >= want, 60),
                        "stored %s of %d" % (self.stats and self.stats.stored_total, want))
        time.sleep(2.0)  # resends of late acks must not add labels
        self.assertEqual(self.stats.stored_total, want)
        self.assertEqual(self.stats.rejected_total, 0)
        counts = dict(zip(self.stats.user_ids, self.stats.user_label_counts))
        self.assertEqual(len(counts), self.n, counts)
        for user, count in counts.items():
            self.assertEqual(count, self.m, user)

    def test_user_weights_latched(self):
        self.assertTrue(self.wait_for(lambda: self.weights is not None, 20))
        w = self.weights
        self.assertEqual(w.env, "hopper")
        self.assertEqual(len(w.user_ids), self.n)
        self.assertEqual(len(w.weights), 3 * self.n)
        for i in range(self.n):
            row = w.weights[3 * i:3 * i + 3]
            self.assertAlmostEqual(sum(row), 1.0, places=9)
            self.assertGreaterEqual(min(row), 0.0)


if __name__ == "__main__":
    rospy.init_node("scripted_users_collector_test")
    rostest.rosrun("prec_sim", "scripted_users_collector", ScriptedUsersCollector)
