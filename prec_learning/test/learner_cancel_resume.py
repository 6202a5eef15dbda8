#!/usr/bin/python3
"""A Learn goal cancelled mid-IQL ends PREEMPTED with its checkpoints on disk; a new goal with
the same run id resumes from them (no SPR again, progress starts where it stopped) and
succeeds with a validated, published bundle. SIGINT mid-run stops the run (ABORTED, its
checkpoints kept) and the node exits cleanly."""
import os
import signal
import sys
import tempfile
import unittest

import rospy
import rostest
from prec_msgs.msg import PolicyBundle

sys.path.insert(0, os.path.dirname(__file__))
import learner_test_util as u  # noqa: E402

STEPS = '{iql: {steps: 600, checkpoint_every: 100}, %s}'


class CancelResume(unittest.TestCase):
    def test_cancel_then_resume(self):
        work = tempfile.mkdtemp(prefix='prec_learner_cancel_')
        _, signing = u.make_keys(work)
        u.wait_for_labels(36)
        learner = u.start_learner(work, rospy.get_param('~db_path'), STEPS % signing)
        bundles = []
        rospy.Subscriber('policy_bundle', PolicyBundle, bundles.append)
        try:
            first = u.Goal(k=2, env='hopper', run_id='cancelled')
            u.wait(lambda: 'iql' in first.stages(), 120, 'IQL feedback')
            first.client.cancel_goal()
            state, result, text = first.finish(60)
            self.assertEqual(u.STATE[state], 'PREEMPTED', text)
            self.assertFalse(result.validated)
            self.assertIn('cancelled', result.verdict)
            run = os.path.join(work, 'runs', 'cancelled')
            self.assertTrue(os.path.isfile(os.path.join(run, 'spr', 'encoder.bin')))
            iql = os.listdir(os.path.join(run, 'iql'))
            self.assertTrue([f for f in iql if f.endswith('.ckpt')], iql)
            self.assertFalse(os.path.exists(os.path.join(run, 'bundle')))
            self.assertEqual(bundles, [], 'a cancelled run published a bundle')

            second = u.Goal(k=2, env='hopper', run_id='cancelled')
            state, result, text = second.finish(150)
            self.assertEqual(u.STATE[state], 'SUCCEEDED', text)
            self.assertTrue(result.validated, result.verdict)
            self.assertNotIn('spr', second.stages(), 'the resumed run trained SPR again')
            self.assertNotIn('em', second.stages(), 'the resumed run ran EM again')
            self.assertGreater(second.feedback[0].progress, 0.08)
            u.wait(lambda: bundles, 10, 'the published bundle')
            self.assertEqual(bundles[-1].run_id, 'cancelled')
        finally:
            u.stop(learner)

    def test_sigint_cancels_the_run_and_exits(self):
        work = tempfile.mkdtemp(prefix='prec_learner_sigint_')
        _, signing = u.make_keys(work)
        u.wait_for_labels(36)
        learner = u.start_learner(work, rospy.get_param('~db_path'), STEPS % signing)
        try:
            goal = u.Goal(k=2, env='hopper', run_id='interrupted')
            u.wait(lambda: 'iql' in goal.stages(), 120, 'IQL feedback')
            learner.send_signal(signal.SIGINT)
            state, result, text = goal.finish(30)
            self.assertEqual(u.STATE[state], 'ABORTED', text)
            self.assertIn('shut down', result.verdict)
            self.assertEqual(learner.wait(30), 0)
            iql = os.listdir(os.path.join(work, 'runs', 'interrupted', 'iql'))
            self.assertTrue([f for f in iql if f.endswith('.ckpt')], iql)
        finally:
            u.stop(learner)


if __name__ == '__main__':
    rospy.init_node('learner_cancel_resume')
    rostest.rosrun('prec_learning', 'learner_cancel_resume', CancelResume)
