#!/usr/bin/python3
"""Prints sim_node's achieved rate from /diagnostics, skipping --skip start-up messages:
`wall_steps_per_second cpu_steps_per_second rtf`, where the wall rate and the real-time factor
are medians over --samples 1-s windows and, with --pid, the CPU rate is the steps done per
CPU second of that process (all its threads) over the same windows. With --sink TOPIC (repeatable)
it is also a consumer of each TOPIC (raw bytes, not deserialised: a policy server reading every
observation, a viewer reading joint_states and /tf) and prints a fourth figure: the messages
that arrived on the first TOPIC over those windows per step the node made. Used by scripts/bench.d/world."""
import argparse
import os
import statistics
import sys
import time

import rospy
from diagnostic_msgs.msg import DiagnosticArray


def cpu_seconds(pid):
    with open("/proc/%d/stat" % pid) as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")  # utime + stime


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=5)
    ap.add_argument("--skip", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--pid", type=int, default=0)
    ap.add_argument("--sink", action="append", default=[])
    args = ap.parse_args(rospy.myargv()[1:])
    rospy.init_node("sim_rate", anonymous=True)
    rates, rtfs, marks = [], [], []  # marks: (steps total, cpu seconds, received) per window
    seen = [0]
    received = [0]

    def on_sink(_):
        received[0] += 1

    def on_diag(msg):
        for status in msg.status:
            values = {kv.key: kv.value for kv in status.values}
            if "steps per second" not in values:
                continue
            seen[0] += 1
            if seen[0] < args.skip:
                continue
            if args.pid:
                marks.append((int(values["steps total"]), cpu_seconds(args.pid), received[0]))
            if seen[0] > args.skip:
                rates.append(float(values["steps per second"]))
                rtfs.append(float(values["achieved real_time_factor"]))

    rospy.Subscriber("/diagnostics", DiagnosticArray, on_diag)
    for i, topic in enumerate(args.sink):
        rospy.Subscriber(topic, rospy.AnyMsg, on_sink if i == 0 else lambda _: None,
                         queue_size=100000)
    deadline = time.time() + args.timeout  # wall time, whatever /use_sim_time says
    while len(rates) < args.samples and time.time() < deadline and not rospy.is_shutdown():
        time.sleep(0.1)
    if len(rates) < args.samples:
        print("sim_rate: only %d diagnostics samples within %.0f s" % (len(rates), args.timeout),
              file=sys.stderr)
        return 1
    cpu_rate = float("nan")
    if len(marks) >= 2 and marks[-1][1] > marks[0][1]:
        cpu_rate = (marks[-1][0] - marks[0][0]) / (marks[-1][1] - marks[0][1])
    line = "%.1f %.1f %.3f" % (statistics.median(rates), cpu_rate, statistics.median(rtfs))
    if args.sink:
        steps = marks[-1][0] - marks[0][0] if len(marks) >= 2 else 0
        line += " %.3f" % ((marks[-1][2] - marks[0][2]) / steps if steps else float("nan"))
    print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
