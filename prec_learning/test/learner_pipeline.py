#!/usr/bin/python3
"""The whole pipeline through the nodes: scripted users' labels in the collector -> a Learn goal
-> a validated bundle published latched on policy_bundle, which verifies against the test's key
(written back to a directory and checked by `prec bundle verify`), with the cluster assignment
of every labelling user -> the policy server accepts it and, for an active user, sends actions
to the sim."""
import os
import subprocess
import sys
import tempfile
import time
import unittest

import rospy
import rosparam
import rostest
from prec_msgs.msg import Action, ClusterAssignment, PolicyBundle
from prec_msgs.srv import SetActiveUser

sys.path.insert(0, os.path.dirname(__file__))
import learner_test_util as u  # noqa: E402

SERVER = os.path.join(u.ROOT, 'devel', 'lib', 'prec_server', 'policy_server_node')


def write_bundle(msg, out):
    """The bundle message as a bundle directory (manifest, signature file, every file)."""
    os.makedirs(out)
    with open(os.path.join(out, 'manifest.json'), 'w') as f:
        f.write(msg.manifest)
    with open(os.path.join(out, 'manifest.sig'), 'w') as f:
        f.write('prec-ed25519-signature %s\n' % bytes(msg.signature).hex())
    for p in msg.policies:
        for name, data in ((p.path, p.weights), (p.head_path, p.head_weights)):
            with open(os.path.join(out, name), 'wb') as f:
                f.write(bytes(data))
    for b in msg.files:
        with open(os.path.join(out, b.path), 'wb') as f:
            f.write(bytes(b.data))


def start_server(work, keys):
    ns = '/policy_server'
    for params, _ in rosparam.load_file(os.path.join(u.ROOT, 'config', 'policy_server.yaml')):
        rosparam.upload_params(ns, params)
    rospy.set_param(ns + '/public_keys', [os.path.join(keys, 'prec_signing.pub')])
    rospy.set_param(ns + '/pool', u.TINY_POOL)
    rospy.set_param(ns + '/accepted_bundle_dir', os.path.join(work, 'accepted'))
    return subprocess.Popen([SERVER, '__name:=policy_server', 'observation:=/sim/observation',
                             'action:=/sim/action'])


class Pipeline(unittest.TestCase):
    def test_labels_to_served_actions(self):
        t0 = time.time()
        work = tempfile.mkdtemp(prefix='prec_learner_pipeline_')
        keys, signing = u.make_keys(work)
        u.wait_for_labels(36)
        bundles, tables, actions = [], [], []
        rospy.Subscriber('policy_bundle', PolicyBundle, bundles.append)
        rospy.Subscriber('cluster_assignment', ClusterAssignment, tables.append)
        learner = u.start_learner(work, rospy.get_param('~db_path'), '{%s}' % signing)
        server = None
        try:
            goal = u.Goal(k=2, env='hopper', run_id='pipeline')
            state, result, text = goal.finish(150)
            self.assertEqual(u.STATE[state], 'SUCCEEDED', text)
            self.assertTrue(result.validated, result.verdict)
            self.assertTrue(goal.feedback, 'no feedback')
            self.assertEqual(sorted(set(goal.stages())),
                             sorted({'spr', 'em', 'relabel', 'iql', 'select', 'validate', 'bundle'}))
            u.wait(lambda: bundles and tables, 10, 'policy_bundle and cluster_assignment')
            b = bundles[-1]
            self.assertEqual((b.run_id, b.env, b.k), ('pipeline', 'hopper', 2))
            self.assertEqual(len(b.signature), 64)
            self.assertTrue(b.policies and all(p.validated for p in b.policies))
            copy = os.path.join(work, 'received')
            write_bundle(b, copy)
            verify = subprocess.run([u.PREC, 'bundle', 'verify', copy, '--public-key',
                                     os.path.join(keys, 'prec_signing.pub')],
                                    stdout=subprocess.PIPE, universal_newlines=True)
            self.assertEqual(verify.returncode, 0, verify.stdout)
            t = tables[-1]
            self.assertEqual(sorted(t.user_ids), ['user%d' % i for i in range(6)])
            self.assertTrue(all(c < 2 for c in t.clusters))
            self.assertEqual(len(t.responsibilities), 12)

            # Served: the policy server takes the latched bundle and drives the sim.
            server = start_server(work, keys)
            rospy.Subscriber('/sim/action', Action, actions.append)
            rospy.wait_for_service('set_active_user', 30)
            activate = rospy.ServiceProxy('set_active_user', SetActiveUser)

            def active():
                r = activate(user_id=t.user_ids[0])
                return r.success
            u.wait(active, 30, 'set_active_user to accept %s' % t.user_ids[0])
            u.wait(lambda: len(actions) >= 10, 20, 'actions served to the sim')
            self.assertLess(time.time() - t0, 180, 'labels to served actions took over 3 minutes')
        finally:
            if server:
                u.stop(server)
            u.stop(learner)


if __name__ == '__main__':
    rospy.init_node('learner_pipeline')
    rostest.rosrun('prec_learning', 'learner_pipeline', Pipeline)
