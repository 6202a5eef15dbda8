#!/usr/bin/python3
"""A bad Learn goal is rejected with a reason naming the field and the value, and the learner
stays up: k = 0, k above the users with labels, an unknown env, a missing store, pool or
config, an inline override with an unknown key, a run id that is not a plain name."""
import os
import sys
import tempfile
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray

sys.path.insert(0, os.path.dirname(__file__))
import learner_test_util as u  # noqa: E402


class BadGoal(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = tempfile.mkdtemp(prefix='prec_learner_bad_goal_')
        cls.db = rospy.get_param('~db_path')
        _, cls.signing = u.make_keys(cls.work)
        u.wait_for_labels(36)
        cls.learner = u.start_learner(cls.work, cls.db, '{%s}' % cls.signing)

    @classmethod
    def tearDownClass(cls):
        u.stop(cls.learner)

    def rejected(self, expect, **fields):
        goal = dict(k=2, env='hopper')
        goal.update(fields)
        state, result, text = u.Goal(**goal).finish(30)
        self.assertEqual(u.STATE[state], 'REJECTED', '%s: %s' % (fields, text))
        for part in expect:
            self.assertIn(part, text, fields)
            self.assertIn(part, result.verdict, fields)
        self.assertFalse(result.validated)

    def test_k_zero(self):
        self.rejected(['k: 0'], k=0)

    def test_k_above_the_users(self):
        self.rejected(['k: 7', 'larger than the 6 users'], k=7)

    def test_unknown_env(self):
        self.rejected(['env', "'moon'"], env='moon')

    def test_missing_store(self):
        self.rejected(['labels_db', '/nonexistent/store.db'], labels_db='/nonexistent/store.db')

    def test_missing_pool(self):
        self.rejected(['pool_path', '/nonexistent/pool.h5'], pool_path='/nonexistent/pool.h5')

    def test_unreadable_config(self):
        self.rejected(['config_path', '/nonexistent/run.yaml'], config_path='/nonexistent/run.yaml')

    def test_unknown_override(self):
        self.rejected(['iql.stpes'], config_yaml='{iql: {stpes: 3}}')

    def test_run_id_not_a_plain_name(self):
        self.rejected(["run_id: '../escape'"], run_id='../escape')

    def test_zy_diagnostics_count_the_rejected_goals(self):
        values = {}

        def on_diagnostics(msg):
            for st in msg.status:
                if st.name.endswith(': learner'):
                    values.update({kv.key: kv.value for kv in st.values})
        sub = rospy.Subscriber('/diagnostics', DiagnosticArray, on_diagnostics)
        u.wait(lambda: values.get('goals_rejected') == '8', 10,
               'diagnostics goals_rejected = 8 (the eight bad goals above)')
        sub.unregister()
        self.assertIn('rejected:', values['last_verdict'])

    def test_zz_still_serves_a_good_goal_afterwards(self):
        # A good goal after the rejections is accepted: the node kept running.
        state, result, text = u.Goal(k=2, env='hopper', run_id='good').finish(150)
        self.assertEqual(u.STATE[state], 'SUCCEEDED', text)
        self.assertTrue(result.validated, result.verdict)
        self.assertTrue(os.path.isfile(os.path.join(result.bundle_dir, 'manifest.sig')))


if __name__ == '__main__':
    rospy.init_node('learner_bad_goal')
    rostest.rosrun('prec_learning', 'learner_bad_goal', BadGoal)
