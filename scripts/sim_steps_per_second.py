#!/usr/bin/python3
"""Prints the sim node's steps per second from its diagnostics: the median of the samples
taken over --seconds after --warmup seconds (the sim reports its rate every period)."""
import argparse
import statistics

import rospy
from diagnostic_msgs.msg import DiagnosticArray

parser = argparse.ArgumentParser()
parser.add_argument('--warmup', type=float, default=3.0)
parser.add_argument('--seconds', type=float, default=10.0)
args = parser.parse_args()
rospy.init_node('sim_steps_per_second', anonymous=True)
samples = []
start = rospy.get_time()


def on_diag(msg):
    if rospy.get_time() - start < args.warmup:
        return
    for s in msg.status:
        for kv in s.values:
            if kv.key == 'steps per second':
                samples.append(float(kv.value))


rospy.Subscriber('/diagnostics', DiagnosticArray, on_diag)
rospy.sleep(args.warmup + args.seconds)
if not samples:
    raise SystemExit('sim_steps_per_second: no sim diagnostics')
print('%.0f' % statistics.median(samples))
