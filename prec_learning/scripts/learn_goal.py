#!/usr/bin/python3
"""Sends a Learn goal to the learner's `learn` action, prints its feedback (at most once a
second, and at every stage change) and its result. Exits 0 when the run was validated.

With --wait-bag BAG it first waits until the collector's stats account for every label of
the bag (stored + duplicates + rejected), so it can start a run after a rosbag replay.

usage: rosrun prec_learning learn_goal.py --k 3 --env hopper [--config FILE] [--config-yaml Y]
           [--run-id ID] [--pool FILE] [--labels-db FILE] [--wait-bag BAG] [--timeout S]
"""
import argparse
import sys
import time

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from prec_msgs.msg import CollectorStats, LearnAction, LearnGoal

STATE_NAMES = {v: k for k, v in GoalStatus.__dict__.items() if k.isupper()}


def bag_label_count(path):
    import rosbag
    with rosbag.Bag(path) as bag:
        return bag.get_message_count(topic_filters=["/labels", "labels"])


def wait_for_labels(count, timeout):
    latest = []
    sub = rospy.Subscriber("collector_stats", CollectorStats, latest.append)
    deadline = time.time() + timeout
    seen = 0
    while time.time() < deadline and not rospy.is_shutdown():
        if latest:
            s = latest[-1]
            seen = s.stored_total + s.duplicates_total + s.rejected_total
            if seen >= count:
                sub.unregister()
                print("learn_goal: the collector has seen all %d labels of the bag (%d stored)"
                      % (count, s.stored_total))
                return True
        time.sleep(0.1)
    print("learn_goal: timed out after %.0f s: the collector saw %d of %d labels"
          % (timeout, seen, count), file=sys.stderr)
    return False


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--k", type=int, required=True)
    p.add_argument("--env", required=True)
    p.add_argument("--config", default="", help="run config ('' = the learner's)")
    p.add_argument("--config-yaml", default="", help="inline overrides ('' = the learner's)")
    p.add_argument("--run-id", default="", help="'' = a new run; an existing id resumes it")
    p.add_argument("--pool", default="")
    p.add_argument("--labels-db", default="")
    p.add_argument("--wait-bag", default="", help="first wait for this bag's labels")
    p.add_argument("--timeout", type=float, default=600.0, help="seconds for the whole run")
    a = p.parse_args(rospy.myargv()[1:])
    rospy.init_node("learn_goal", anonymous=True)

    if a.wait_bag and not wait_for_labels(bag_label_count(a.wait_bag), a.timeout):
        return 1
    client = actionlib.SimpleActionClient("learn", LearnAction)
    if not client.wait_for_server(rospy.Duration(60)):
        print("learn_goal: no `learn` action server after 60 s", file=sys.stderr)
        return 1
    goal = LearnGoal(k=a.k, env=a.env, config_path=a.config, config_yaml=a.config_yaml,
                     run_id=a.run_id, pool_path=a.pool, labels_db=a.labels_db)
    last = {"t": 0.0, "stage": None}

    def on_feedback(f):
        now = time.time()
        if f.stage == last["stage"] and now - last["t"] < 1.0:
            return
        last.update(t=now, stage=f.stage)
        eta = "%4.0f s" % f.eta_seconds if f.eta_seconds >= 0 else "   ? s"
        print("learn_goal: %5.1f%%  eta %s  %-8s %s" % (100 * f.progress, eta, f.stage, f.message))
        sys.stdout.flush()

    t0 = time.time()
    client.send_goal(goal, feedback_cb=on_feedback)
    if not client.wait_for_result(rospy.Duration(a.timeout)):
        print("learn_goal: no result after %.0f s; cancelling" % a.timeout, file=sys.stderr)
        client.cancel_goal()
        return 1
    state = client.get_state()
    r = client.get_result()
    print("learn_goal: %s after %.1f s" % (STATE_NAMES.get(state, state), time.time() - t0))
    if r is not None:
        print("learn_goal: run %s: %s" % (r.run_id, r.verdict))
        if r.bundle_dir:
            print("learn_goal: bundle %s" % r.bundle_dir)
    else:
        print("learn_goal: %s" % client.get_goal_status_text())
    return 0 if state == GoalStatus.SUCCEEDED and r is not None and r.validated else 1


if __name__ == "__main__":
    sys.exit(main())
