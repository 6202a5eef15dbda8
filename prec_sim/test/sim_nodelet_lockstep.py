#!/usr/bin/python3
"""rostest client for sim_nodelet.test: answers every observation of the lockstep SimNodelet
with an action and checks one step per action (steps consecutive within an episode, none
while no action comes), and that the diagnostics count no lockstep timeout beyond start-up."""
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from prec_msgs.msg import Action, Observation

STEPS = 300


def wait_until(cond, timeout=30.0):
    end = time.time() + timeout
    while time.time() < end:
        if cond():
            return True
        time.sleep(0.05)
    return cond()


class SimNodeletLockstep(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.obs, self.diag = [], []
        self.pub = rospy.Publisher("action", Action, queue_size=10, tcp_nodelay=True)
        rospy.Subscriber("observation", Observation, self.on_obs, queue_size=1000,
                         tcp_nodelay=True)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diag)

    def on_obs(self, m):
        with self.lock:
            self.obs.append(m)
            n = len(self.obs)
        if n <= STEPS:  # answer with an action that names the answered step
            a = Action()
            a.header.stamp = m.header.stamp
            a.data = [0.1 * ((n % 10) / 10.0), -0.05, 0.0]
            self.pub.publish(a)

    def on_diag(self, m):
        for s in m.status:
            if s.name.endswith("simulation"):
                self.diag.append({kv.key: kv.value for kv in s.values})

    def test_one_step_per_action(self):
        self.assertTrue(wait_until(lambda: self.pub.get_num_connections() > 0))
        # The first observation may have gone out before this node subscribed: the lockstep
        # timeout then steps once with the held action, and the loop starts from there.
        self.assertTrue(wait_until(lambda: len(self.obs) > STEPS, 40), len(self.obs))
        time.sleep(1.0)
        with self.lock:
            obs = list(self.obs)
        # After the last answer nothing more is sent, so the robot waits (timeout 2 s).
        self.assertLessEqual(len(obs), STEPS + 2)
        for prev, cur in zip(obs, obs[1:]):
            if cur.episode == prev.episode:
                self.assertEqual(cur.step, prev.step + 1)
            else:
                self.assertEqual(cur.step, 0)
        self.assertTrue(wait_until(lambda: len(self.diag) > 0, 5))
        timeouts = int(self.diag[-1]["lockstep timeouts"])
        self.assertLessEqual(timeouts, 2, self.diag[-1])  # start-up, and the wait at the end


if __name__ == "__main__":
    rospy.init_node("sim_nodelet_lockstep")
    rostest.rosrun("prec_sim", "sim_nodelet_lockstep", SimNodeletLockstep)
