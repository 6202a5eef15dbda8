#!/usr/bin/python3
"""Publishes 1,000 labels to a running collector: 850 valid, 50 duplicates, 100 malformed in
ten different ways. Asserts the exact stored count (in the stats and in the SQLite file), the
status of every ack, and the rejects by reason. Then exercises submit_labels and export_labels.
"""
import collections
import math
import os
import random
import sqlite3
import sys
import tempfile
import time
import unittest

import h5py
import rospy
import rostest
from collector_test_util import remove_db, wait
from prec_msgs.msg import CollectorStats, LabelAck, PreferenceLabel
from prec_msgs.srv import ExportLabels, SubmitLabels

STORED, DUPLICATE, REJECTED = LabelAck.STORED, LabelAck.DUPLICATE, LabelAck.REJECTED
N_SEGMENTS = 6  # test/fixtures/tiny_pool_hopper.h5
OBS, ACT = 11, 3


def label(label_id, user="u00", segment="0", value=1.0):
    m = PreferenceLabel()
    m.header.stamp = rospy.Time(1000, 0)
    m.label_id, m.user_id, m.segment_id, m.value = label_id, user, segment, value
    return m


def inline(m, length=5, state_dim=OBS, env="hopper"):
    m.has_segment = True
    s = m.segment
    s.env, s.length, s.state_dim, s.action_dim = env, length, state_dim, ACT
    s.states = [0.1] * (length * state_dim)
    s.actions = [0.0] * (length * ACT)
    return m


def malformed(i):
    """The 100 malformed labels: ten kinds, ten each. Returns (message, reason code)."""
    kind, lid = i % 10, "bad-%03d" % i
    if kind == 0:
        return label(lid, user=""), "user_id"
    if kind == 1:
        return label(lid, user="x" * 65), "user_id"
    if kind == 2:
        return label(lid, user="bad user!"), "user_id"
    if kind == 3:
        return label(lid, value=0.7), "value"
    if kind == 4:
        return label(lid, value=float("nan")), "value"
    if kind == 5:
        return label(lid, segment=str(N_SEGMENTS + i)), "segment_id"
    if kind == 6:
        return label(lid, segment="03"), "segment_id"
    if kind == 7:
        return label(""), "label_id"
    if kind == 8:
        return inline(label(lid), state_dim=17), "segment.state_dim"
    m = inline(label(lid))
    m.segment.states[7] = float("inf")
    return m, "segment.states"


def build_stream(seed=7):
    rng = random.Random(seed)
    valid = [label("ok-%03d" % i, "u%02d" % (i % 17), str(i % N_SEGMENTS), [0.0, 0.5, 1.0][i % 3])
             for i in range(850)]
    for m in valid[::85]:  # a few valid labels carry an inline segment instead of a pool id
        inline(m)
        m.segment_id = "unregistered"
    bad = [malformed(i) for i in range(100)]
    stream = valid + [m for m, _ in bad]
    rng.shuffle(stream)
    # Duplicates are replays of valid labels, inserted after their original.
    for src in rng.sample(valid, 50):
        first = stream.index(src)
        stream.insert(rng.randint(first + 1, len(stream)), src)
    return stream, valid, collections.Counter(code for _, code in bad)


class Collector1000(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("collector_1000_test")
        cls.acks = []
        cls.stats = None
        rospy.Subscriber("label_acks", LabelAck, cls.acks.append, queue_size=5000)
        rospy.Subscriber("collector_stats", CollectorStats, cls.on_stats)
        cls.pub = rospy.Publisher("labels", PreferenceLabel, queue_size=2000)
        cls.db = rospy.get_param("/collector/db_path")
        wait(lambda: cls.pub.get_num_connections() > 0 and cls.stats is not None, 30, "collector")

    @classmethod
    def on_stats(cls, m):
        cls.stats = m

    @classmethod
    def tearDownClass(cls):
        remove_db(cls.db)

    def test_1_topic_stream(self):
        # The ack publisher must be connected to us before we send, or early acks are lost.
        time.sleep(1.0)
        stream, valid, reject_codes = build_stream()
        self.assertEqual(len(stream), 1000)
        for m in stream:
            self.pub.publish(m)
        wait(lambda: len(self.acks) >= 1000, 60, "1000 acks")
        time.sleep(0.5)  # any extra ack would arrive now
        self.assertEqual(len(self.acks), 1000)

        # Expected status per label, in send order: first sight stored, replay duplicate.
        expected = collections.defaultdict(list)
        seen = set()
        valid_ids = {m.label_id for m in valid}
        for m in stream:
            if m.label_id not in valid_ids:
                expected[m.label_id].append(REJECTED)
            elif m.label_id in seen:
                expected[m.label_id].append(DUPLICATE)
            else:
                seen.add(m.label_id)
                expected[m.label_id].append(STORED)
        got = collections.defaultdict(list)
        for a in self.acks:
            got[a.label_id].append(a.status)
            if a.status == REJECTED:
                self.assertTrue(a.reason, "reject of %r has no reason" % a.label_id)
            else:
                self.assertEqual(a.reason, "")
        self.assertEqual(dict(got), dict(expected))
        # The reason names the field and the value.
        by_id = {a.label_id: a for a in self.acks}
        self.assertEqual(by_id["bad-003"].reason, "value: 0.7 is not one of 0, 0.5, 1")
        self.assertIn("user_id: 'bad user!'", by_id["bad-002"].reason)
        self.assertIn("segment_id: '03'", by_id["bad-006"].reason)
        self.assertIn("segment.state_dim: 17", by_id["bad-008"].reason)

        wait(lambda: self.stats.stored_total + self.stats.duplicates_total
             + self.stats.rejected_total == 1000, 10, "stats")
        s = self.stats
        self.assertEqual(s.stored_total, 850)
        self.assertEqual(s.duplicates_total, 50)
        self.assertEqual(s.rejected_total, 100)
        self.assertEqual(dict(zip(s.reject_reasons, s.reject_counts)), dict(reject_codes))
        per_user = collections.Counter(m.user_id for m in valid)
        self.assertEqual(dict(zip(s.user_ids, s.user_label_counts)), dict(per_user))
        with sqlite3.connect(self.db) as db:
            self.assertEqual(db.execute("SELECT COUNT(*) FROM labels").fetchone()[0], 850)
            self.assertEqual(db.execute("SELECT COUNT(DISTINCT label_id) FROM labels")
                             .fetchone()[0], 850)
            self.assertEqual(db.execute("SELECT COUNT(*) FROM labels WHERE seg_env IS NOT NULL")
                             .fetchone()[0], 10)
            self.assertEqual(db.execute("PRAGMA journal_mode").fetchone()[0], "wal")

    def test_2_service_and_export(self):
        rospy.wait_for_service("submit_labels", 10)
        submit = rospy.ServiceProxy("submit_labels", SubmitLabels)
        # ok-001 replayed with the content it was stored with (u01, segment 1, value 0.5) is a
        # duplicate; ok-000 replayed with other content (it was stored with an inline segment
        # and value 0) is a conflict, rejected naming both.
        res = submit([label("svc-1", "svc_user", "2", 0.5), label("ok-001", "u01", "1", 0.5),
                      label("svc-2", "svc_user", "2", math.inf), label("ok-000")])
        self.assertEqual([a.status for a in res.acks], [STORED, DUPLICATE, REJECTED, REJECTED])
        self.assertEqual([a.label_id for a in res.acks], ["svc-1", "ok-001", "svc-2", "ok-000"])
        self.assertIn("value: inf", res.acks[2].reason)
        self.assertIn("label_id", res.acks[3].reason)

        export = rospy.ServiceProxy("export_labels", ExportLabels)
        with tempfile.TemporaryDirectory() as tmp:
            r = export("csv", os.path.join(tmp, "labels.csv"))
            self.assertTrue(r.success, r.message)
            self.assertEqual(r.count, 851)
            with open(os.path.join(tmp, "labels.csv")) as f:
                self.assertEqual(len(f.read().splitlines()), 852)  # header + rows
            r = export("hdf5", os.path.join(tmp, "labels.h5"))
            self.assertTrue(r.success, r.message)
            self.assertEqual(r.count, 841)  # the 10 inline-segment labels have no pool row
            with h5py.File(os.path.join(tmp, "labels.h5"), "r") as f:
                self.assertEqual(f["labels/value"].shape, (841,))
                self.assertNotIn("ground_truth", f)
                self.assertEqual(f.attrs["env"], "hopper")
            r = export("xml", os.path.join(tmp, "labels.xml"))
            self.assertFalse(r.success)
            self.assertIn("'xml'", r.message)
        # The node kept running after the bad request and still serves.
        self.assertEqual(submit([label("svc-3", "svc_user")]).acks[0].status, STORED)


if __name__ == "__main__":
    rostest.rosrun("prec_server", "collector_1000", Collector1000, sys.argv)
