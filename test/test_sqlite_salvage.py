# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Rows of a damaged .db3 read straight from its pages: what SQLite no longer finds."""
from pathlib import Path
import sqlite3

from footstep_planner.bags.sqlite_salvage import page_size_of, salvage_messages

TALKER = Path(__file__).parent / 'data' / 'rosbag2' / 'sqlite3' / 'talker' / 'talker.db3'


def _rows(path):
    with sqlite3.connect(f'file:{path}?mode=ro', uri=True) as db:
        return db.execute('SELECT id, topic_id, timestamp, data FROM messages ORDER BY id'
                          ).fetchall()


def test_an_intact_file_gives_every_row_sqlite_gives():
    rows, lost = salvage_messages(TALKER)
    assert lost == 0 and len(rows) > 0
    assert [(r[0], r[1], r[2], bytes(r[3])) for r in rows] == \
        [(i, t, ts, bytes(d)) for i, t, ts, d in _rows(TALKER)]


def test_rows_after_an_id_only():
    rows, _ = salvage_messages(TALKER)
    later, _ = salvage_messages(TALKER, after_id=rows[2][0])
    assert [r[0] for r in later] == [r[0] for r in rows[3:]]


def test_a_cut_file_keeps_the_rows_it_still_holds(tmp_path):
    data = TALKER.read_bytes()
    size = page_size_of(data[:100])
    assert size in (512, 1024, 2048, 4096, 8192, 16384, 32768, 65536)
    cut = tmp_path / 'cut.db3'
    cut.write_bytes(data[:len(data) - size])       # the last page gone
    rows, _ = salvage_messages(cut)
    whole, _ = salvage_messages(TALKER)
    assert {r[0] for r in rows} <= {r[0] for r in whole}


def test_nothing_readable_is_no_rows_not_an_error(tmp_path):
    junk = tmp_path / 'junk.db3'
    junk.write_bytes(b'not a database at all' * 10)
    assert salvage_messages(junk) == ([], 0)
    assert salvage_messages(tmp_path / 'missing.db3') == ([], 0)
