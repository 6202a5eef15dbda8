"""Shared by the policy-server rostests: a tiny signed bundle trained with the prec CLI, the
server started on it, bundles as PolicyBundle messages, and the server's diagnostics."""
import os
import subprocess
import tempfile
import threading

import rospy
from diagnostic_msgs.msg import DiagnosticArray
from prec_msgs.msg import BundleFile, PolicyArtifact, PolicyBundle

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), '..', '..'))
PREC = os.path.join(ROOT, 'devel', 'lib', 'prec_learning', 'prec')
SERVER = os.path.join(ROOT, 'devel', 'lib', 'prec_server', 'policy_server_node')
TINY_POOL = os.path.join(ROOT, 'test', 'fixtures', 'tiny_pool_hopper.h5')
CI_CONFIG = os.path.join(ROOT, 'config', 'ci.yaml')


def run(args, **kw):
    env = dict(os.environ, OPENBLAS_NUM_THREADS='1')
    subprocess.run(args, check=True, env=env, stdout=subprocess.DEVNULL, **kw)


def sample_users(out, dist, users, labels, seed, pool=TINY_POOL):
    """`prec users sample` (noise 0): scripted users' labels with their ground truth."""
    run([PREC, 'users', 'sample', '--env', 'hopper', '--dist', dist, '--noise', '0', '--seed',
         str(seed), '--pool', pool, '--out', out, '--users', str(users), '--labels', str(labels),
         '--config', os.path.join(ROOT, 'config')])
    return out


def train_bundle(work, dist='three_groups', users=12, k=2, seed=0, pool=TINY_POOL, labels=6):
    """Keys, scripted labels and `prec train` at the tiny scale; returns (bundle dir, keys dir)."""
    keys = os.path.join(work, 'keys')
    run([PREC, 'keys', 'generate', '--out', keys])
    labels_file = sample_users(os.path.join(work, 'labels.h5'), dist, users, labels, seed, pool)
    sign = '{deploy: {signing_key: %s/prec_signing.key, public_keys: [%s/prec_signing.pub]}}' % (
        keys, keys)
    run([PREC, 'train', '--env', 'hopper', '--k', str(k), '--pool', pool, '--labels', labels_file,
         '--out', os.path.join(work, 'run'), '--config', CI_CONFIG, '--set', sign, '--quiet'])
    return os.path.join(work, 'run', 'bundle'), keys


def start_server(work, bundle_dir, keys, pool=TINY_POOL, extra=None):
    """policy_server_node with config/policy_server.yaml and the test's paths."""
    import rosparam
    ns = '/policy_server'
    for params, _ in rosparam.load_file(os.path.join(ROOT, 'config', 'policy_server.yaml')):
        rosparam.upload_params(ns, params)
    rospy.set_param(ns + '/bundle_dir', bundle_dir)
    rospy.set_param(ns + '/public_keys', [os.path.join(keys, 'prec_signing.pub')])
    rospy.set_param(ns + '/pool', pool)
    rospy.set_param(ns + '/accepted_bundle_dir', os.path.join(work, 'accepted'))
    for key, value in (extra or {}).items():
        rospy.set_param(ns + '/' + key, value)
    return subprocess.Popen([SERVER, '__name:=policy_server'])


def read(path, mode='rb'):
    with open(path, mode) as f:
        return f.read()


def bundle_message(bundle_dir, run_id='tiny'):
    """The bundle directory as the learner publishes it."""
    m = PolicyBundle()
    m.run_id = run_id
    m.manifest = read(os.path.join(bundle_dir, 'manifest.json'), 'r')
    sig_path = os.path.join(bundle_dir, 'manifest.sig')
    if os.path.exists(sig_path):
        m.signature = bytes.fromhex(read(sig_path, 'r').split()[-1])
    for name in sorted(os.listdir(bundle_dir)):
        if name in ('manifest.json', 'manifest.sig'):
            continue
        f = BundleFile(path=name, data=read(os.path.join(bundle_dir, name)))
        m.files.append(f)
    return m


class Diagnostics:
    """The latest key/value pairs of the server's diagnostics status."""

    def __init__(self):
        self.values = {}
        self.cond = threading.Condition()
        rospy.Subscriber('/diagnostics', DiagnosticArray, self._on)

    def _on(self, msg):
        for s in msg.status:
            if 'policy server' in s.name:
                with self.cond:
                    self.values = {kv.key: kv.value for kv in s.values}
                    self.cond.notify_all()

    def wait_for(self, predicate, timeout):
        deadline = rospy.get_time() + timeout
        with self.cond:
            while not predicate(self.values):
                left = deadline - rospy.get_time()
                if left <= 0:
                    return False
                self.cond.wait(min(left, 0.2))
        return True
