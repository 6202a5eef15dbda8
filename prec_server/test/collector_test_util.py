"""Helpers shared by the collector rostests (imported from the test scripts' own folder)."""
import os
import time

import rospy


def wait(cond, timeout, what):
    """Polls cond() until it holds; fails the test naming what it waited for."""
    deadline = time.time() + timeout
    while not cond():
        if time.time() > deadline or rospy.is_shutdown():
            raise AssertionError("timed out after %ss waiting for %s" % (timeout, what))
        time.sleep(0.05)


def remove_db(path):
    """Removes a SQLite store and its WAL side files."""
    for suffix in ("", "-wal", "-shm"):
        if os.path.exists(path + suffix):
            os.remove(path + suffix)
