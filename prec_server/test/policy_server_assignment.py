#!/usr/bin/env python3
"""A new scripted user is assigned (AssignUser, from their labels alone) to the cluster whose
members' ground-truth weights are nearest to theirs. The bundle is trained at the test scale on
the committed hopper pool (30 three-group users x 50 labels, K = 3): the tiny 6-segment fixture
pool cannot separate the groups. New users are drawn with another seed; at least 90% of them
must land in their nearest cluster."""
import json
import os
import shutil
import sys
import tempfile
import unittest

import h5py
import numpy as np
import rospy
import rostest
from prec_msgs.msg import PreferenceLabel
from prec_msgs.srv import AssignUser

sys.path.insert(0, os.path.dirname(__file__))
import policy_server_util as util  # noqa: E402

POOL = os.path.join(util.ROOT, 'data', 'pools', 'hopper.h5')
NEW_USERS, NEW_LABELS = 30, 50


def labels_and_weights(path):
    with h5py.File(path, 'r') as f:
        ids = [x.decode() if isinstance(x, bytes) else str(x) for x in f['users/ids'][()]]
        return (ids, f['labels/user'][()], f['labels/segment'][()], f['labels/value'][()],
                f['ground_truth/w'][()])


class PolicyServerAssignment(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('policy_server_assignment')
        cls.work = tempfile.mkdtemp(prefix='prec_psa_')
        cls.bundle, keys = util.train_bundle(cls.work, users=30, k=3, pool=POOL, labels=50)
        cls.server = util.start_server(cls.work, cls.bundle, keys, pool=POOL)
        rospy.wait_for_service('/assign_user', timeout=120)
        cls.assign = rospy.ServiceProxy('/assign_user', AssignUser)

    @classmethod
    def tearDownClass(cls):
        cls.server.terminate()
        cls.server.wait(10)
        shutil.rmtree(cls.work, ignore_errors=True)

    def test_new_users_join_the_nearest_cluster(self):
        manifest = json.loads(util.read(os.path.join(self.bundle, 'manifest.json'), 'r'))
        ids, _, _, _, w = labels_and_weights(os.path.join(self.work, 'labels.h5'))
        row = {u: i for i, u in enumerate(ids)}
        centres = {c['index']: np.mean([w[row[u]] for u in c['users']], axis=0)
                   for c in manifest['clusters'] if c['users'] and c.get('policy')}
        self.assertEqual(len(centres), 3)
        new = util.sample_users(os.path.join(self.work, 'new.h5'), 'three_groups', NEW_USERS,
                                NEW_LABELS, 1, POOL)
        new_ids, user, segment, value, new_w = labels_and_weights(new)
        right = 0
        for i, uid in enumerate(new_ids):
            name = 'new_' + uid
            labels = [PreferenceLabel(user_id=name, segment_id=str(int(s)), value=float(v))
                      for u, s, v in zip(user, segment, value) if u == i]
            res = self.assign(user_id=name, labels=labels, suggest=0)
            self.assertTrue(res.success, res.message)
            self.assertEqual(res.labels_used, NEW_LABELS)
            nearest = min(centres, key=lambda k: np.sum((centres[k] - new_w[i]) ** 2))
            right += res.cluster == nearest
        self.assertGreaterEqual(right, int(0.9 * NEW_USERS),
                                '%d of %d new users in their nearest cluster' % (right, NEW_USERS))
        print('%d of %d new users assigned to their nearest cluster' % (right, NEW_USERS))


if __name__ == '__main__':
    rostest.rosrun('prec_server', 'policy_server_assignment', PolicyServerAssignment)
