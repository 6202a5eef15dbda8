#!/usr/bin/env python3
"""The sim and the policy server as nodelets in one manager (launch/closed_loop.launch): once a
user is active, every lockstep step is driven by a served action, so the sim advances and
never falls back to a lockstep timeout. Both sides busy-poll (poll:=0.001), so the polling path
is the one under test here; sim_nodelet.test covers the sleeping one.
Private params: ~inline (the server's observation_inline, default false) and ~nodelet (default
true; false runs the two as processes over TCP)."""
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import unittest

import rospy
from diagnostic_msgs.msg import DiagnosticArray
import rostest
from prec_msgs.srv import SetActiveUser

sys.path.insert(0, os.path.dirname(__file__))
import policy_server_util as util  # noqa: E402


class PolicyServerNodelet(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('policy_server_nodelet')
        cls.work = tempfile.mkdtemp(prefix='prec_psn_')
        cls.bundle, keys = util.train_bundle(cls.work)
        cls.diag = util.Diagnostics()
        cls.inline = bool(rospy.get_param('~inline', False))
        nodelet = bool(rospy.get_param('~nodelet', True))
        cls.launch = subprocess.Popen(
            ['roslaunch', os.path.join(util.ROOT, 'launch', 'closed_loop.launch'),
             'nodelet:=%s' % str(nodelet).lower(), 'poll:=0.001',
             'inline:=%s' % str(cls.inline).lower(), 'bundle_dir:=' + cls.bundle,
             'public_key:=' + os.path.join(keys, 'prec_signing.pub'), 'pool:=' + util.TINY_POOL,
             'accepted_bundle_dir:=' + os.path.join(cls.work, 'accepted')],
            stdout=subprocess.DEVNULL)

    @classmethod
    def tearDownClass(cls):
        cls.launch.send_signal(signal.SIGINT)
        cls.launch.wait(30)
        shutil.rmtree(cls.work, ignore_errors=True)

    def test_served_actions_drive_the_lockstep_sim(self):
        rospy.wait_for_service('/sim/set_active_user', timeout=90)
        res = rospy.ServiceProxy('/sim/set_active_user', SetActiveUser)(user_id='user01')
        self.assertTrue(res.success, res.message)
        samples = []  # the sim's diagnostics statuses, as key -> value
        rospy.Subscriber('/diagnostics', DiagnosticArray,
                         lambda m: samples.extend(
                             {kv.key: kv.value for kv in s.values} for s in m.status
                             if any(kv.key == 'steps total' for kv in s.values)))
        deadline = rospy.get_time() + 30
        while len(samples) < 4 and rospy.get_time() < deadline:
            rospy.sleep(0.2)
        self.assertGreaterEqual(len(samples), 4, 'no sim diagnostics')
        first, last = samples[1], samples[-1]
        self.assertGreater(int(last['steps total']), int(first['steps total']) + 100)
        self.assertEqual(last['lockstep timeouts'], first['lockstep timeouts'],
                         'a lockstep step had to use a held action')
        self.assertTrue(self.diag.wait_for(lambda v: int(v.get('actions', '0')) > 100, 10))
        answered = 'inline' if self.inline else 'observation thread'
        self.assertTrue(self.diag.wait_for(
            lambda v: answered in v.get('observations answered', ''), 10),
            'the server does not report observations answered %s' % answered)
        self.assertEqual(self.diag.values['observations rejected'], '0')


if __name__ == '__main__':
    rostest.rosrun('prec_server', 'policy_server_nodelet', PolicyServerNodelet)
