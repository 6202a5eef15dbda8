#!/usr/bin/python3
"""Prints sim_node's achieved rate from /diagnostics: the median over --samples messages
(after skipping --skip start-up messages) of "steps per second" and the achieved real-time
factor, as `steps_per_second RTF`. Used by scripts/bench.d/world."""
import argparse
import statistics
import sys

import rospy
from diagnostic_msgs.msg import DiagnosticArray


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=5)
    ap.add_argument("--skip", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=60.0)
    args = ap.parse_args(rospy.myargv()[1:])
    rospy.init_node("sim_rate", anonymous=True)
    rates, rtfs = [], []
    seen = [0]

    def on_diag(msg):
        for status in msg.status:
            values = {kv.key: kv.value for kv in status.values}
            if "steps per second" not in values:
                continue
            seen[0] += 1
            if seen[0] > args.skip:
                rates.append(float(values["steps per second"]))
                rtfs.append(float(values["achieved real_time_factor"]))

    rospy.Subscriber("/diagnostics", DiagnosticArray, on_diag)
    deadline = rospy.Time.now().to_sec() + args.timeout
    while len(rates) < args.samples and rospy.Time.now().to_sec() < deadline:
        rospy.sleep(0.1)
    if len(rates) < args.samples:
        print("sim_rate: only %d diagnostics samples within %.0f s" % (len(rates), args.timeout),
              file=sys.stderr)
        return 1
    print("%.1f %.3f" % (statistics.median(rates), statistics.median(rtfs)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
