#!/usr/bin/python3
"""The serving half of `make demo`: waits until the policy server serves the learner's bundle
of RUN_ID, assigns every user of the learner's cluster_assignment (and one new user, from the
labels in --new-user LABELS.h5) with assign_user, then makes each user active in turn with
set_active_user and counts the actions the server sends the sim while that user is active.

usage: demo_serve.py --run-id ID [--new-user LABELS.h5] [--seconds-per-user 1.0] [--timeout 60]
"""
import argparse
import sys
import threading
import time

import rospy
from diagnostic_msgs.msg import DiagnosticArray
from prec_msgs.msg import Action, ClusterAssignment, PreferenceLabel
from prec_msgs.srv import AssignUser, SetActiveUser


class Latest:
    """The latest message of a topic, and a count of messages."""

    def __init__(self, topic, cls):
        self.msg, self.count = None, 0
        self.lock = threading.Lock()
        rospy.Subscriber(topic, cls, self._on)

    def _on(self, m):
        with self.lock:
            self.msg, self.count = m, self.count + 1


def server_status(diag):
    m = diag.msg
    for s in (m.status if m else []):
        if 'policy server' in s.name:
            return {kv.key: kv.value for kv in s.values}
    return {}


def wait(cond, timeout, what):
    deadline = time.time() + timeout
    while not cond():
        if time.time() > deadline or rospy.is_shutdown():
            raise SystemExit("demo_serve: timed out after %.0f s waiting for %s" % (timeout, what))
        time.sleep(0.1)


def new_user_labels(path, user_id):
    import h5py
    with h5py.File(path, 'r') as f:
        segments = f['labels/segment'][:]
        values = f['labels/value'][:]
    return [PreferenceLabel(label_id='%s-%d' % (user_id, i), user_id=user_id,
                            segment_id=str(int(s)), value=float(v))
            for i, (s, v) in enumerate(zip(segments, values))]


def main():
    p = argparse.ArgumentParser()
    p.add_argument('--run-id', required=True)
    p.add_argument('--new-user', default='', help='label file of a user the learner never saw')
    p.add_argument('--seconds-per-user', type=float, default=1.0)
    p.add_argument('--timeout', type=float, default=60.0)
    a = p.parse_args(rospy.myargv()[1:])
    rospy.init_node('demo_serve', anonymous=True)
    diag = Latest('/diagnostics', DiagnosticArray)
    table = Latest('cluster_assignment', ClusterAssignment)
    actions = Latest('/sim/action', Action)

    wait(lambda: server_status(diag).get('bundle run_id') == a.run_id, a.timeout,
         'the policy server to serve run %s' % a.run_id)
    s = server_status(diag)
    print('demo_serve: the policy server serves %s (%s)' % (s.get('bundle dir'),
                                                            s.get('bundle verdict')))
    wait(lambda: table.msg is not None and table.msg.run_id == a.run_id, a.timeout,
         'cluster_assignment of run %s' % a.run_id)
    learned = dict(zip(table.msg.user_ids, table.msg.clusters))

    rospy.wait_for_service('assign_user', a.timeout)
    assign = rospy.ServiceProxy('assign_user', AssignUser)
    users = [(u, []) for u in table.msg.user_ids]
    if a.new_user:
        users.append(('new-user', new_user_labels(a.new_user, 'new-user')))
    print('%-16s %8s %8s %11s %7s  %s' % ('user', 'learner', 'assigned', 'confidence', 'labels',
                                           'next segments to label'))
    agree = 0
    for user, labels in users:
        r = assign(user_id=user, labels=labels, suggest=3)
        if not r.success:
            print('%-16s refused: %s' % (user, r.message))
            continue
        known = learned.get(user)
        agree += int(known == r.cluster)
        print('%-16s %8s %8d %11.3f %7d  %s' % (user, '-' if known is None else known, r.cluster,
                                                r.confidence, r.labels_used,
                                                ' '.join(r.suggested_segments)))
    print('demo_serve: %d of %d known users assigned to the learner\'s cluster'
          % (agree, len(learned)))

    rospy.wait_for_service('set_active_user', a.timeout)
    activate = rospy.ServiceProxy('set_active_user', SetActiveUser)
    driven = activated = 0
    for user, _ in users:
        r = activate(user_id=user)
        if not r.success:
            print('demo_serve: set_active_user %s refused: %s' % (user, r.message))
            continue
        activated += 1
        before = actions.count
        time.sleep(a.seconds_per_user)
        n = actions.count - before
        driven += int(n > 0)
        print('demo_serve: %-16s cluster %d drives the sim: %d actions in %.1f s'
              % (user, r.cluster, n, a.seconds_per_user))
    # A user of a withheld cluster (its policy failed the gate) is refused, by design.
    print('demo_serve: %d of %d users drove the sim (%d refused: no validated policy for them)'
          % (driven, len(users), len(users) - activated))
    return 0 if activated > 0 and driven == activated else 1


if __name__ == '__main__':
    sys.exit(main())
