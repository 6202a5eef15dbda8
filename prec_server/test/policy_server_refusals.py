#!/usr/bin/env python3
"""The policy server refuses tampered bundles (a flipped byte, unsigned, signed by a wrong key)
with their reason and keeps serving actions from the old one; bad observations (NaN, wrong
size) and AssignUser requests with malformed or too few labels get a reason, without a crash;
a restarted server serves the last accepted bundle again."""
import json
import math
import os
import shutil
import sys
import tempfile
import threading
import unittest

import nacl.signing
import rospy
import rostest
from prec_msgs.msg import Action, ClusterAssignment, Observation, PreferenceLabel
from prec_msgs.srv import AssignUser, SetActiveUser

sys.path.insert(0, os.path.dirname(__file__))
import policy_server_util as util  # noqa: E402

OBS_DIM = 11  # hopper


class PolicyServerRefusals(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('policy_server_refusals')
        cls.work = tempfile.mkdtemp(prefix='prec_ps_')
        cls.bundle, cls.keys = util.train_bundle(cls.work)
        cls.run_id = json.loads(util.read(os.path.join(cls.bundle, 'manifest.json'), 'r'))['run_id']
        cls.diag = util.Diagnostics()
        cls.actions = []
        cls.action_event = threading.Event()
        rospy.Subscriber('/action', Action, cls._on_action)
        cls.obs_pub = rospy.Publisher('/observation', Observation, queue_size=10)
        cls.bundle_pub = rospy.Publisher('/policy_bundle', util.PolicyBundle, queue_size=1,
                                         latch=True)
        cls.server = util.start_server(cls.work, cls.bundle, cls.keys)
        rospy.wait_for_service('/set_active_user', timeout=60)
        cls.assign = rospy.ServiceProxy('/assign_user', AssignUser)
        res = rospy.ServiceProxy('/set_active_user', SetActiveUser)(user_id='user01')
        assert res.success, res.message

    @classmethod
    def tearDownClass(cls):
        cls.server.terminate()
        cls.server.wait(10)
        shutil.rmtree(cls.work, ignore_errors=True)

    @classmethod
    def _on_action(cls, msg):
        cls.actions.append(msg)
        cls.action_event.set()

    def alive(self):
        self.assertIsNone(self.server.poll(), 'the server process exited')

    def act(self, values, expect=True):
        """Publishes one observation; True when an action came back within 2 s."""
        self.action_event.clear()
        n = len(self.actions)
        deadline = rospy.get_time() + 5
        while self.obs_pub.get_num_connections() == 0 and rospy.get_time() < deadline:
            rospy.sleep(0.05)
        obs = Observation(env='hopper', observation=values)
        obs.header.stamp = rospy.Time.now()
        self.obs_pub.publish(obs)
        got = self.action_event.wait(2.0 if expect else 1.0)
        return got and len(self.actions) > n

    def refused(self, message, reason):
        before = int(self.diag.values.get('bundles refused', '0'))
        self.bundle_pub.publish(message)
        ok = self.diag.wait_for(lambda v: int(v.get('bundles refused', '0')) > before, 30)
        self.assertTrue(ok, 'no refusal counted for ' + reason)
        self.assertIn(reason, self.diag.values['last refusal'])
        self.assertEqual(self.diag.values['bundle run_id'], self.run_id)
        self.alive()
        self.assertTrue(self.act([0.1] * OBS_DIM), 'the old bundle stopped serving')

    def test_1_serves_actions(self):
        self.assertTrue(self.diag.wait_for(lambda v: v.get('bundle run_id') == self.run_id, 30))
        self.assertTrue(self.act([0.0] * OBS_DIM))
        a = self.actions[-1].data
        self.assertEqual(len(a), 3)
        self.assertTrue(all(math.isfinite(x) and -1 <= x <= 1 for x in a))

    def test_2_flipped_byte_refused(self):
        m = util.bundle_message(self.bundle)
        policy = next(f for f in m.files if f.path == 'policy_0.bin')
        data = bytearray(policy.data)
        data[len(data) // 2] ^= 0x01
        policy.data = bytes(data)
        self.refused(m, 'hash mismatch (policy_0.bin)')

    def test_3_unsigned_refused(self):
        m = util.bundle_message(self.bundle)
        m.signature = b''
        self.refused(m, 'unsigned')

    def test_4_wrong_key_refused(self):
        m = util.bundle_message(self.bundle)
        m.signature = nacl.signing.SigningKey.generate().sign(m.manifest.encode()).signature
        self.refused(m, 'bad signature')

    def test_5_bad_observations_rejected(self):
        before = int(self.diag.values.get('observations rejected', '0'))
        self.assertFalse(self.act([float('nan')] + [0.0] * (OBS_DIM - 1), expect=False))
        self.assertFalse(self.act([0.0] * (OBS_DIM + 2), expect=False))
        self.assertTrue(self.diag.wait_for(
            lambda v: int(v.get('observations rejected', '0')) >= before + 2, 10))
        self.assertIn('observation: 13 values, the policy takes 11',
                      self.diag.values['last rejected observation'])
        self.alive()
        self.assertTrue(self.act([0.0] * OBS_DIM))

    def label(self, segment, value, user='newbie'):
        return PreferenceLabel(user_id=user, segment_id=segment, value=value)

    def test_6_assign_user_reasons(self):
        res = self.assign(user_id='newbie', labels=[self.label('0', 1.0)], suggest=0)
        self.assertFalse(res.success)
        self.assertIn('labels: 1, needs at least 3', res.message)
        res = self.assign(user_id='newbie',
                          labels=[self.label('0', 1.0), self.label('1', 0.7), self.label('2', 0)])
        self.assertFalse(res.success)
        self.assertIn('0.7', res.message)
        res = self.assign(user_id='newbie',
                          labels=[self.label('0', 1.0), self.label('x7', 0), self.label('2', 0)])
        self.assertFalse(res.success)
        self.assertIn("labels[1].segment_id: 'x7'", res.message)
        res = self.assign(user_id='newbie', labels=[self.label('0', 1.0, user='other')] * 3)
        self.assertFalse(res.success)
        self.assertIn("labels[0].user_id: 'other'", res.message)
        self.alive()
        res = self.assign(user_id='newbie',
                          labels=[self.label('0', 1.0), self.label('1', 0), self.label('2', 1.0)],
                          suggest=2)
        self.assertTrue(res.success, res.message)
        self.assertEqual(len(res.responsibilities), 2)
        self.assertAlmostEqual(sum(res.responsibilities), 1.0, places=5)
        self.assertEqual(res.labels_used, 3)
        self.assertEqual(len(res.suggested_segments), 2)
        self.assertFalse(set(res.suggested_segments) & {'0', '1', '2'})

    def test_6b_learners_table_of_the_served_run_only(self):
        pub = rospy.Publisher('/cluster_assignment', ClusterAssignment, queue_size=1, latch=True)
        set_active = rospy.ServiceProxy('/set_active_user', SetActiveUser)
        pub.publish(ClusterAssignment(run_id='another-run', k=2, user_ids=['from_learner'],
                                      clusters=[1], responsibilities=[0.1, 0.9]))
        rospy.sleep(1.0)
        res = set_active(user_id='from_learner')
        self.assertFalse(res.success)
        self.assertIn("'from_learner' is not assigned", res.message)
        pub.publish(ClusterAssignment(run_id=self.run_id, k=2, user_ids=['from_learner'],
                                      clusters=[1], responsibilities=[0.1, 0.9]))
        deadline = rospy.get_time() + 10
        while not res.success and rospy.get_time() < deadline:
            rospy.sleep(0.2)
            res = set_active(user_id='from_learner')
        self.assertTrue(res.success, res.message)
        self.assertEqual(res.cluster, 1)
        self.assertTrue(set_active(user_id='user01').success)

    def test_7_restart_reloads_the_accepted_bundle(self):
        self.server.terminate()
        self.server.wait(10)
        with self.diag.cond:
            self.diag.values = {}
        type(self).server = util.start_server(self.work, '', self.keys)  # no bundle_dir
        self.assertTrue(self.diag.wait_for(lambda v: v.get('bundle run_id') == self.run_id, 60),
                        'the restarted server did not reload the accepted bundle')
        self.assertEqual(self.diag.values['bundle dir'], os.path.join(self.work, 'accepted'))
        res = rospy.ServiceProxy('/set_active_user', SetActiveUser)(user_id='user01')
        self.assertTrue(res.success, res.message)
        self.assertTrue(self.act([0.0] * OBS_DIM))


if __name__ == '__main__':
    rostest.rosrun('prec_server', 'policy_server_refusals', PolicyServerRefusals)
