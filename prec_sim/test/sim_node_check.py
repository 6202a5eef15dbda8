#!/usr/bin/python3
"""rostest client for sim_node (halfcheetah, use_sim_time): pause, reset, step 100 steps, and
check the observations, the tf frames, the clock, the markers, bad-action rejection, and that
joint_states and /tf come at their rates in simulated time (sim_node.test sets both to RATE)
with the last frame of a blocking step call always published."""
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from prec_msgs.msg import Action, Observation
from prec_msgs.srv import PauseSim, ResetSim, StepSim
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray

BODIES = {"torso", "bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot"}
DT = 0.05  # halfcheetah: 0.01 s x frame skip 5
RATE = 5.0  # Hz of simulated time: ~joint_state_rate and ~tf_rate in sim_node.test


def wait_until(cond, timeout=20.0):
    end = time.time() + timeout  # wall time: rospy time follows the sim clock here
    while time.time() < end:
        if cond():
            return True
        time.sleep(0.05)
    return cond()


class SimNodeTest(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.obs, self.clock, self.frames, self.markers, self.diag = [], [], set(), [], []
        self.joints, self.torso_tf = [], []  # stamps (s)
        rospy.Subscriber("observation", Observation, self.keep(self.obs), queue_size=1000)
        rospy.Subscriber("/clock", Clock, self.keep(self.clock), queue_size=1000)
        rospy.Subscriber("/tf", TFMessage, self.on_tf, queue_size=1000)
        rospy.Subscriber("geom_markers", MarkerArray, self.keep(self.markers))
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.keep(self.diag))
        rospy.Subscriber("joint_states", JointState, self.on_joints, queue_size=1000)
        for name in ("pause", "reset", "step"):
            rospy.wait_for_service(name, timeout=30)
        self.pause = rospy.ServiceProxy("pause", PauseSim)
        self.reset = rospy.ServiceProxy("reset", ResetSim)
        self.step = rospy.ServiceProxy("step", StepSim)
        self.action = rospy.Publisher("action", Action, queue_size=10)
        # Each test starts with the node running free at RTF 1: wait until its topics reach us.
        self.assertTrue(self.pause(False).success)
        self.assertTrue(wait_until(lambda: len(self.obs) > 0 and len(self.clock) > 0))

    def keep(self, store):
        def cb(msg):
            with self.lock:
                store.append(msg)
        return cb

    def on_tf(self, msg):
        with self.lock:
            for t in msg.transforms:
                if t.header.frame_id == "world":
                    self.frames.add(t.child_frame_id)
                    if t.child_frame_id == "torso":
                        self.torso_tf.append(t.header.stamp.to_sec())

    def on_joints(self, msg):
        with self.lock:
            self.joints.append(msg.header.stamp.to_sec())

    def test_reset_step_100(self):
        self.assertTrue(self.pause(True).success)
        res = self.reset(7)
        self.assertTrue(res.success, res.message)
        self.assertEqual(len(res.observation), 17)
        out = self.step(100)
        self.assertTrue(out.success, out.message)
        self.assertEqual(out.steps_done, 100)
        self.assertFalse(out.terminated)  # halfcheetah never terminates
        self.assertEqual(len(out.observation), 17)
        time.sleep(1.0)  # let the last messages arrive

        with self.lock:
            obs = list(self.obs)
            clock = [c.clock.to_sec() for c in self.clock]
            frames = set(self.frames)
        episode = max(o.episode for o in obs)
        mine = [o for o in obs if o.episode == episode]
        # The reset frame (step 0) and exactly 100 steps, in order, nothing else.
        self.assertEqual([o.step for o in mine], list(range(0, 101)))
        self.assertTrue(all(o.env == "halfcheetah" and len(o.observation) == 17 for o in mine))
        self.assertEqual(list(mine[-1].observation), list(out.observation))
        # The clock never goes back (the reset included) and advanced 100 * dt over the steps.
        self.assertTrue(all(b >= a for a, b in zip(clock, clock[1:])), "clock went backwards")
        t_reset = mine[0].header.stamp.to_sec()
        self.assertAlmostEqual(mine[-1].header.stamp.to_sec() - t_reset, 100 * DT, places=6)
        self.assertAlmostEqual(clock[-1], mine[-1].header.stamp.to_sec(), places=6)
        self.assertGreater(t_reset, 0.0)  # it ran free before the pause; reset kept the time
        # tf: world -> every body.
        self.assertTrue(BODIES <= frames, "missing frames: %s" % (BODIES - frames))

        # Running free refuses blocking steps; pausing again accepts them.
        self.assertTrue(self.pause(False).success)
        refused_free = self.step(5)
        self.assertFalse(refused_free.success)
        self.assertIn("running free", refused_free.message)
        self.assertTrue(self.pause(True).success)
        self.assertTrue(self.step(1).success)

    def test_joint_states_and_tf_at_their_sim_rate(self):
        self.assertTrue(self.pause(True).success)
        self.assertTrue(self.reset(11).success)
        out = self.step(100)
        self.assertTrue(out.success, out.message)
        self.assertEqual(out.steps_done, 100)
        time.sleep(1.0)
        with self.lock:
            obs = list(self.obs)
            joints, torso = list(self.joints), list(self.torso_tf)
        episode = max(o.episode for o in obs)
        mine = [o for o in obs if o.episode == episode]
        t_reset, t_end = mine[0].header.stamp.to_sec(), mine[-1].header.stamp.to_sec()
        self.assertAlmostEqual(t_end - t_reset, 100 * DT, places=6)
        for name, stamps in (("joint_states", joints), ("tf", torso)):
            during = [t for t in stamps if t_reset + 1e-9 < t <= t_end + 1e-9]
            # 100 steps = 5 s at RATE: one message per 1/RATE slot (25, or 26 when a slot
            # falls on the first step), plus the last step's if it was not on a slot.
            self.assertGreaterEqual(len(during), int(100 * DT * RATE), (name, during))
            self.assertLessEqual(len(during), int(100 * DT * RATE) + 2, (name, during))
            gaps = [b - a for a, b in zip(during, during[1:])]
            # Every gap but the last (to the final frame) is exactly one slot: DT divides it.
            for g in gaps[:-1]:
                self.assertAlmostEqual(g, 1.0 / RATE, places=6, msg=(name, gaps))
            self.assertGreater(gaps[-1], 0.0, (name, gaps))
            self.assertLessEqual(gaps[-1], 1.0 / RATE + 1e-6, (name, gaps))
            # The blocking step call left the final pose on the topic.
            self.assertAlmostEqual(during[-1], t_end, places=6, msg=name)

    def test_markers_latched(self):
        self.assertTrue(wait_until(lambda: len(self.markers) > 0))
        markers = self.markers[0].markers
        # floor + torso + head + 6 limbs, capsules drawn with two end caps each.
        self.assertEqual(len(markers), 1 + 3 * 8)
        self.assertTrue(all(m.frame_locked for m in markers))

    def test_bad_actions_rejected_node_keeps_running(self):
        self.assertTrue(self.pause(True).success)
        self.assertTrue(wait_until(lambda: self.action.get_num_connections() > 0))
        self.action.publish(Action(data=[0.1] * 5))  # wrong size
        self.action.publish(Action(data=[float("nan")] * 6))
        self.action.publish(Action(data=[0.25] * 6))  # good: this one must hold

        def holds():
            out = self.step(1)
            with self.lock:
                last = self.obs[-1] if self.obs else None
            return out.success and last is not None and list(last.action) == [0.25] * 6
        if not self.step(1).success:
            self.reset(1)
        self.assertTrue(wait_until(holds, 10.0))

        def rejected():
            with self.lock:
                for arr in self.diag:
                    for s in arr.status:
                        for kv in s.values:
                            if kv.key == "rejected actions" and int(kv.value) >= 2:
                                return True
            return False
        self.assertTrue(wait_until(rejected, 10.0), "diagnostics do not count the rejections")


if __name__ == "__main__":
    rospy.init_node("sim_node_check")
    rostest.rosrun("prec_sim", "sim_node_check", SimNodeTest)
