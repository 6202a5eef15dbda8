#!/usr/bin/python3
"""Clean shutdown: a collector holding a pending batch (its latency timer is set to 10 min) is
sent SIGINT, as roslaunch does. It must commit and ack that batch before it exits."""
import os
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time
import unittest

import rosparam
import rospy
import rostest
from collector_test_util import wait
from prec_msgs.msg import CollectorStats, LabelAck, PreferenceLabel

POOL = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "test", "fixtures",
                    "tiny_pool_hopper.h5")
CONFIG = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "config",
                      "collector.yaml")


class CollectorShutdown(unittest.TestCase):
    def test_sigint_flushes_pending_batch(self):
        rospy.init_node("collector_shutdown_test")
        acks, stats = [], []
        rospy.Subscriber("label_acks", LabelAck, acks.append)
        rospy.Subscriber("collector_stats", CollectorStats, stats.append)
        pub = rospy.Publisher("labels", PreferenceLabel, queue_size=100)
        with tempfile.TemporaryDirectory() as tmp:
            db = os.path.join(tmp, "labels.db")
            # The node's private parameters: config/collector.yaml, then the overrides below.
            for params, _ in rosparam.load_file(CONFIG):
                rosparam.upload_params(rospy.resolve_name("collector"), params)
            node = subprocess.Popen(["rosrun", "prec_server", "collector_node",
                                     "__name:=collector", "_segment_pool:=" + POOL,
                                     "_db_path:=" + db, "_batch_max_latency_ms:=600000",
                                     "_batch_max_labels:=1000"])
            try:
                wait(lambda: stats and pub.get_num_connections() > 0, 30, "collector up")
                time.sleep(1.0)  # the ack link to us is up too
                for i in range(10):
                    m = PreferenceLabel(label_id="pending-%d" % i, user_id="u", segment_id="1",
                                        value=0.5)
                    pub.publish(m)
                time.sleep(1.0)
                self.assertEqual(acks, [], "acked before any commit was due")
                node.send_signal(signal.SIGINT)
                self.assertEqual(node.wait(timeout=30), 0)
            finally:
                if node.poll() is None:
                    node.kill()
            with sqlite3.connect(db) as c:
                self.assertEqual(c.execute("SELECT COUNT(*) FROM labels").fetchone()[0], 10)
            wait(lambda: len(acks) == 10, 5, "acks of the flushed batch")
            self.assertTrue(all(a.status == LabelAck.STORED for a in acks))


if __name__ == "__main__":
    rostest.rosrun("prec_server", "collector_shutdown", CollectorShutdown, sys.argv)
