#!/usr/bin/python3
"""Waits for the collector's latched stats to account for at least --seen labels (stored +
duplicates + rejected), then prints them: stored labels per user and rejects by reason.

usage: rosrun prec_server collector_stats.py [--seen N] [--timeout S]
"""
import argparse
import sys
import time

import rospy
from prec_msgs.msg import CollectorStats


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--seen", type=int, default=0, help="labels the stats must account for")
    p.add_argument("--timeout", type=float, default=30.0)
    a = p.parse_args(rospy.myargv()[1:])
    rospy.init_node("collector_stats", anonymous=True, disable_signals=True)
    latest = []
    rospy.Subscriber("collector_stats", CollectorStats, latest.append)
    deadline = time.time() + a.timeout
    while time.time() < deadline:
        if latest:
            s = latest[-1]
            if s.stored_total + s.duplicates_total + s.rejected_total >= a.seen:
                print_stats(s)
                return 0
        time.sleep(0.05)
    if latest:
        print_stats(latest[-1])
    print("collector_stats: timed out after %.0f s waiting for %d labels" % (a.timeout, a.seen),
          file=sys.stderr)
    return 1


def print_stats(s):
    print("stored %d, duplicates %d, rejected %d" % (s.stored_total, s.duplicates_total,
                                                     s.rejected_total))
    print("%-24s %8s" % ("user", "stored"))
    for user, n in zip(s.user_ids, s.user_label_counts):
        print("%-24s %8d" % (user, n))
    if s.reject_reasons:
        print("%-24s %8s" % ("reject reason", "count"))
        for reason, n in zip(s.reject_reasons, s.reject_counts):
            print("%-24s %8d" % (reason, n))


if __name__ == "__main__":
    sys.exit(main())
