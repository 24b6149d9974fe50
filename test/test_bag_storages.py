# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The two storages behind the bag reader, mcap_storage and sqlite_storage.

They give the same interface (scan, channels, open, load, select), so the same messages of
the same bag come out of either: the rosbag2 talker test bag in its MCAP and sqlite3 forms.
"""
from pathlib import Path

from footstep_planner.bags import mcap_storage, sqlite_storage
import pytest

DATA = Path(__file__).parent / 'data' / 'rosbag2'
FORMS = {'mcap': (mcap_storage, DATA / 'talker' / 'talker.mcap'),
         'sqlite3': (sqlite_storage, DATA / 'sqlite3' / 'talker' / 'talker.db3')}


def _messages(storage, path) -> tuple:
    """Return the topics and every (log ns, topic, bytes) of a file, by both load and select."""
    scan = storage.scan_file(path)
    assert scan.damage == [] and scan.complete
    channels = storage.channels(scan, {}, [])
    handle = storage.open_file(path)
    loaded, selected = [], []
    try:
        for ref in scan.chunks:
            items, damage = storage.load(handle, str(path), ref)
            assert damage is None
            loaded += [(m[0], channels[m[2]][0], bytes(m[4])) for m in items]
            keep = {cid: ch[0] for cid, ch in channels.items()}
            items, per_channel, damage = storage.select(handle, str(path), ref, keep)
            assert damage is None and sum(per_channel.values()) == len(items)
            selected += [(m[0], m[2], bytes(m[3])) for m in items]
    finally:
        handle.close()
    loaded += [(m[0], channels[m[2]][0], bytes(m[4])) for m in scan.loose]
    topics = {ch[0]: ch[1] for ch in channels.values()}
    return topics, sorted(loaded), sorted(selected + [
        (m[0], channels[m[2]][0], bytes(m[4])) for m in scan.loose])


@pytest.mark.parametrize('form', sorted(FORMS))
def test_load_and_select_give_the_same_messages(form):
    storage, path = FORMS[form]
    topics, loaded, selected = _messages(storage, path)
    assert loaded and loaded == selected
    assert all(topic in topics for _, topic, _ in loaded)


def test_both_storages_give_the_same_talker_messages():
    mcap_topics, mcap_msgs, _ = _messages(*FORMS['mcap'])
    db3_topics, db3_msgs, _ = _messages(*FORMS['sqlite3'])
    assert {t for _, t, _ in mcap_msgs} == {t for _, t, _ in db3_msgs}
    assert [(t, b) for _, t, b in mcap_msgs] == [(t, b) for _, t, b in db3_msgs]
    assert all(db3_topics[t] == mcap_topics[t] for t in db3_topics)
