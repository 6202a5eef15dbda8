#!/usr/bin/python3
"""The learner killed with SIGKILL mid-IQL (once a cluster's step checkpoint is on disk): a new
learner node, given the same goal, resumes the run from its checkpoints (no SPR or EM again)
and succeeds with a validated bundle."""
import os
import signal
import sys
import tempfile
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.dirname(__file__))
import learner_test_util as u  # noqa: E402

STEPS = '{iql: {steps: 600, checkpoint_every: 100}, %s}'


class SigkillResume(unittest.TestCase):
    def test_killed_mid_iql_then_resumed_by_a_new_node(self):
        work = tempfile.mkdtemp(prefix='prec_learner_sigkill_')
        _, signing = u.make_keys(work)
        u.wait_for_labels(36)
        db = rospy.get_param('~db_path')
        overrides = STEPS % signing
        run = os.path.join(work, 'runs', 'killed')
        ckpt = os.path.join(run, 'iql', 'cluster_0.ckpt')
        learner = u.start_learner(work, db, overrides)
        try:
            first = u.Goal(k=2, env='hopper', run_id='killed')
            u.wait(lambda: os.path.exists(ckpt), 120, ckpt)
            learner.send_signal(signal.SIGKILL)
            learner.wait(10)
        finally:
            u.stop(learner)
        self.assertFalse(os.path.isfile(os.path.join(run, 'iql', 'policy_0.bin')) and
                         os.path.isfile(os.path.join(run, 'iql', 'policy_1.bin')),
                         'IQL had finished before the kill: the test proves nothing')
        self.assertFalse(os.path.exists(os.path.join(run, 'bundle')))

        learner = u.start_learner(work, db, overrides)
        try:
            second = u.Goal(k=2, env='hopper', run_id='killed')
            state, result, text = second.finish(150)
            self.assertEqual(u.STATE[state], 'SUCCEEDED', text)
            self.assertTrue(result.validated, result.verdict)
            self.assertEqual(result.run_id, 'killed')
            self.assertNotIn('spr', second.stages(), 'the resumed run trained SPR again')
            self.assertNotIn('em', second.stages(), 'the resumed run ran EM again')
            self.assertTrue(os.path.isfile(os.path.join(result.bundle_dir, 'manifest.sig')))
        finally:
            u.stop(learner)
        del first


if __name__ == '__main__':
    rospy.init_node('learner_sigkill_resume')
    rostest.rosrun('prec_learning', 'learner_sigkill_resume', SigkillResume)
