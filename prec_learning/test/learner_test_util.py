"""Shared by the learner rostests: throwaway signing keys, the learner node started as a child
process on config/learner.yaml with the test's paths, and Learn goals with their feedback."""
import os
import signal
import subprocess
import threading
import time

import actionlib
import rospy
import rosparam
from actionlib_msgs.msg import GoalStatus
from prec_msgs.msg import CollectorStats, LearnAction, LearnGoal

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), '..', '..'))
PREC = os.path.join(ROOT, 'devel', 'lib', 'prec_learning', 'prec')
LEARNER = os.path.join(ROOT, 'devel', 'lib', 'prec_learning', 'learner_node')
TINY_POOL = os.path.join(ROOT, 'test', 'fixtures', 'tiny_pool_hopper.h5')
CI_CONFIG = os.path.join(ROOT, 'config', 'ci.yaml')


def wait(cond, timeout, what):
    """Polls cond() until it holds; fails the test naming what it waited for."""
    deadline = time.time() + timeout
    while not cond():
        if time.time() > deadline or rospy.is_shutdown():
            raise AssertionError('timed out after %ss waiting for %s' % (timeout, what))
        time.sleep(0.05)


def make_keys(work):
    """A throwaway key pair in WORK/keys; returns the deploy overrides that use it."""
    keys = os.path.join(work, 'keys')
    subprocess.run([PREC, 'keys', 'generate', '--out', keys], check=True,
                   stdout=subprocess.DEVNULL)
    return keys, 'deploy: {signing_key: %s/prec_signing.key, public_keys: [%s/prec_signing.pub]}' % (
        keys, keys)


def wait_for_labels(count, timeout=60):
    """Waits until the collector's stats show COUNT stored labels."""
    latest = []
    sub = rospy.Subscriber('collector_stats', CollectorStats, latest.append)
    wait(lambda: latest and latest[-1].stored_total >= count, timeout,
         '%d labels in the collector' % count)
    sub.unregister()


def start_learner(work, labels_db, config_yaml=''):
    """learner_node with config/learner.yaml and the test's paths (runs in WORK/runs)."""
    ns = '/learner'
    if rospy.has_param(ns):
        rospy.delete_param(ns)
    for params, _ in rosparam.load_file(os.path.join(ROOT, 'config', 'learner.yaml')):
        rosparam.upload_params(ns, params)
    rospy.set_param(ns + '/runs_dir', os.path.join(work, 'runs'))
    rospy.set_param(ns + '/config', CI_CONFIG)
    rospy.set_param(ns + '/config_yaml', config_yaml)
    rospy.set_param(ns + '/pool', TINY_POOL)
    rospy.set_param(ns + '/labels_db', labels_db)
    env = dict(os.environ, OPENBLAS_NUM_THREADS='1')
    return subprocess.Popen([LEARNER, '__name:=learner'], env=env)


def stop(process, sig=signal.SIGINT, timeout=30):
    if process.poll() is None:
        process.send_signal(sig)
        process.wait(timeout)


class Goal:
    """One Learn goal: its feedback as it arrives, then its final state and result."""

    def __init__(self, timeout=60, **fields):
        self.client = actionlib.SimpleActionClient('learn', LearnAction)
        if not self.client.wait_for_server(rospy.Duration(timeout)):
            raise AssertionError('no learn action server after %ss' % timeout)
        self.feedback = []
        self.lock = threading.Lock()
        self.client.send_goal(LearnGoal(**fields), feedback_cb=self._on_feedback)

    def _on_feedback(self, f):
        with self.lock:
            self.feedback.append(f)

    def stages(self):
        with self.lock:
            return [f.stage for f in self.feedback]

    def finish(self, timeout):
        """Waits for the result; returns (state, result, status text)."""
        if not self.client.wait_for_result(rospy.Duration(timeout)):
            raise AssertionError('no Learn result after %ss (feedback: %s)'
                                 % (timeout, self.stages()[-3:]))
        return self.client.get_state(), self.client.get_result(), self.client.get_goal_status_text()


STATE = {v: k for k, v in GoalStatus.__dict__.items() if k.isupper()}
