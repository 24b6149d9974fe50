# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Damaged MCAP files, generated from a good one, scanned.

Truncated at random offsets, bytes flipped inside chunks, summary cut off. The scan never
raises, keeps every message it can prove intact, and reports where the damage starts. Chunk
positions come from the mcap library's own index of the good file, not from the code under
test.
"""
from footstep_planner.bags import mcap_scan
from footstep_planner.bags.writer import BagWriter
from hypothesis import given, HealthCheck, settings
from hypothesis import strategies as st
from mcap.reader import make_reader
from mcap.stream_reader import StreamReader
from nav_msgs.msg import Odometry
import pytest

T0_NS = 1_600_000_000_000_000_000


def _good_file(directory, compression: str):
    bag = directory / f'good_{compression}'
    with BagWriter(bag, chunk_bytes=3000, compression=compression) as writer:
        for i in range(120):
            msg = Odometry()
            msg.child_frame_id = 'com'
            msg.pose.pose.position.x = 0.001 * i
            writer.write_message('/com_state', msg, T0_NS + 1_000_000 * i)
    path = bag / f'{bag.name}_0.mcap'
    data = path.read_bytes()
    with open(path, 'rb') as fh:
        reader = make_reader(fh)
        summary = reader.get_summary()
        messages = [(m.log_time, bytes(m.data)) for _, _, m in reader.iter_messages()]
    chunks = sorted(summary.chunk_indexes, key=lambda c: c.chunk_start_offset)
    # which message times each chunk holds, from the library's own chunk parser
    per_chunk = []
    for index in chunks:
        with open(path, 'rb') as fh:
            fh.seek(index.chunk_start_offset)
            records = StreamReader(fh, skip_magic=True).records
            per_chunk.append({m.log_time for m in records_until_chunk_end(records)})
    return data, messages, chunks, per_chunk


def records_until_chunk_end(records):
    for record in records:
        if type(record).__name__ != 'Message':
            if type(record).__name__ in ('MessageIndex', 'DataEnd'):
                return
            continue
        yield record


@pytest.fixture(scope='module', params=['zstd', 'none'])
def good(request, tmp_path_factory):
    return _good_file(tmp_path_factory.mktemp('scan'), request.param)


def _scan_bytes(tmp_path, name, data):
    path = tmp_path / name
    path.write_bytes(data)
    scan = mcap_scan.scan_file(path)
    buf = mcap_scan.open_buffer(path) if data else None
    found = []
    try:
        for ref in scan.chunks:
            found += [(m[0], bytes(m[4])) for m in mcap_scan.load_chunk(buf, ref)]
    finally:
        if buf is not None:
            buf.close()
    found += [(m[0], m[4]) for m in scan.loose]
    return scan, found


def test_good_file_is_complete(tmp_path, good):
    data, messages, chunks, _ = good
    scan, found = _scan_bytes(tmp_path, 'ok.mcap', data)
    assert scan.complete and scan.damage == [] and scan.profile == 'ros2'
    assert sorted(found) == sorted(messages) and len(chunks) > 10
    assert [c.topic for c in scan.channels.values()] == ['/com_state']


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(fraction=st.floats(0.0, 1.0, exclude_max=True))
def test_truncated_anywhere_keeps_every_whole_chunk(tmp_path, good, fraction):
    data, messages, chunks, per_chunk = good
    cut = int(fraction * len(data))
    scan, found = _scan_bytes(tmp_path, 'cut.mcap', data[:cut])
    assert not scan.complete and scan.damage
    assert scan.damage[0].offset <= cut
    assert set(found) <= set(messages)
    whole = set()
    for index, times in zip(chunks, per_chunk):
        if index.chunk_start_offset + index.chunk_length <= cut:
            whole |= times
    assert whole <= {t for t, _ in found}


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data_strategy=st.data())
def test_flipped_byte_in_a_chunk_loses_only_that_chunk(tmp_path, good, data_strategy):
    data, messages, chunks, per_chunk = good
    k = data_strategy.draw(st.integers(0, len(chunks) - 1), label='chunk')
    index = chunks[k]
    # the chunk's records: the last compressed_size bytes of the chunk record
    records_start = index.chunk_start_offset + index.chunk_length - index.compressed_size
    pos = data_strategy.draw(st.integers(records_start, records_start
                                         + index.compressed_size - 1), label='byte')
    flip = data_strategy.draw(st.integers(1, 255), label='xor')
    damaged = bytearray(data)
    damaged[pos] ^= flip
    scan, found = _scan_bytes(tmp_path, 'flip.mcap', bytes(damaged))
    if not scan.damage:
        # some bits of a zstd/lz4 frame do not change what it decompresses to (e.g. in
        # its header); then the records, CRC checked, are intact and nothing may be lost
        assert sorted(found) == sorted(messages)
        return
    lost = per_chunk[k]
    assert {t for t, _ in found} == {t for t, _ in messages} - lost
    assert set(found) <= set(messages)
    assert len(scan.damage) == 1 and scan.damage[0].offset == index.chunk_start_offset
    assert any(word in scan.damage[0].reason for word in ('CRC', 'zstd', 'decompressed'))


@settings(max_examples=60, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(pos_fraction=st.floats(0.0, 1.0, exclude_max=True), flip=st.integers(1, 255))
def test_flipped_byte_anywhere_never_raises(tmp_path, good, pos_fraction, flip):
    data, messages, _, _ = good
    damaged = bytearray(data)
    damaged[int(pos_fraction * len(data))] ^= flip
    scan, found = _scan_bytes(tmp_path, 'any.mcap', bytes(damaged))
    # whatever it keeps passed a CRC or came from outside chunks; it is never more than
    # the file held, and a damaged structure is always reported
    assert len(found) <= len(messages) + 1
    if not scan.complete:
        assert scan.damage


def test_summary_missing_keeps_all_messages(tmp_path, good):
    data, messages, _, _ = good
    summary_start = _footer(data).summary_start
    # cut where the recorder died after the data section, before the summary
    scan, found = _scan_bytes(tmp_path, 'nosummary.mcap', data[:summary_start])
    assert sorted(found) == sorted(messages)
    assert not scan.complete and 'without a footer' in scan.damage[0].reason
    assert scan.damage[0].offset == summary_start


def _footer(data):
    from io import BytesIO
    records = list(StreamReader(BytesIO(data[-(29 + 8):]), skip_magic=True).records)
    return records[0]


def test_not_mcap_and_empty_files(tmp_path):
    scan, found = _scan_bytes(tmp_path, 'text.mcap', b'hello, this is not a bag\n' * 10)
    assert found == [] and 'bad magic' in scan.damage[0].reason
    scan, found = _scan_bytes(tmp_path, 'empty.mcap', b'')
    assert found == [] and 'empty' in scan.damage[0].reason


def test_chunk_claiming_huge_size_is_damage_not_allocation():
    with pytest.raises(ValueError, match='claims'):
        mcap_scan.decompress('zstd', b'\0' * 10, mcap_scan.MAX_CHUNK_BYTES + 1)
    with pytest.raises(ValueError, match='unsupported'):
        mcap_scan.decompress('bz2', b'', 0)
    raw = b'records' * 10
    assert mcap_scan.decompress('', raw, len(raw)) == raw
    import zstandard
    frame = zstandard.compress(raw * 100)  # its header says 7000 bytes
    with pytest.raises(ValueError, match='frame claims 7000 bytes'):
        mcap_scan.decompress('zstd', frame, 70)
    assert mcap_scan.decompress('zstd', frame, 7000) == raw * 100


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(cut=st.floats(0.0, 1.0), flip=st.integers(0, 10**6), keep=st.booleans())
def test_chunk_messages_is_iter_chunk_messages(tmp_path, good, cut, flip, keep):
    """
    Check the replay's chunk walk against iter_chunk_messages.

    It gives the same messages (sorted by log time), stops at the same damage, and counts
    them per channel.
    """
    records, scan = _damaged_chunk(tmp_path, good, cut, flip)
    expected = sorted((m for kind, m in mcap_scan.iter_chunk_messages(records)
                       if kind == 'message'), key=lambda m: m[0])
    wanted = {cid: f'topic{cid}' for cid in scan.channels} if keep else {}
    got, counts = mcap_scan.chunk_messages(records, wanted)
    assert got == [(m[0], m[1], f'topic{m[2]}', m[4]) for m in expected if m[2] in wanted]
    assert sum(counts.values()) == len(expected)


def _damaged_chunk(tmp_path, good, cut, flip):
    """
    Return one chunk's records of the good file, damaged, and the good file's scan.

    The records are cut at ``cut`` and have one byte flipped.
    """
    data, *_ = good
    scan, _ = _scan_bytes(tmp_path, 'ok.mcap', data)
    buf = mcap_scan.open_buffer(tmp_path / 'ok.mcap')
    try:
        records, error = mcap_scan.read_chunk(buf, scan.chunks[flip % len(scan.chunks)])
    finally:
        buf.close()
    assert error is None
    records = bytearray(records[:int(cut * len(records))])
    if records:
        records[flip % len(records)] ^= 0xFF
    return bytes(records), scan


@settings(max_examples=60, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(cut=st.floats(0.0, 1.0), flip=st.integers(0, 10**6))
def test_chunk_summary_is_iter_chunk_messages(tmp_path, good, cut, flip):
    """
    Check the scan's payload-free chunk walk against iter_chunk_messages.

    It finds the same counts, time range, schema/channel records and first damage.
    """
    records, _ = _damaged_chunk(tmp_path, good, cut, flip)
    items = list(mcap_scan.iter_chunk_messages(records))
    messages = [m for kind, m in items if kind == 'message']
    counts = {}
    for m in messages:
        counts[m[2]] = counts.get(m[2], 0) + 1
    times = (min(m[0] for m in messages), max(m[0] for m in messages)) if messages else None
    errors = [e for kind, e in items if kind == 'error']
    got_counts, got_times, got_records, got_error = mcap_scan.chunk_summary(records)
    assert (got_counts, got_times) == (counts, times)
    assert got_records == [r for kind, r in items if kind in ('schema', 'channel')]
    assert got_error == (errors[0] if errors else None)


def test_scan_copies_no_payload_out_of_a_chunk(tmp_path, good, monkeypatch):
    """Scanning only counts a chunk's messages: the payload-copying walk is for loading."""
    data, *_ = good
    expected, _ = _scan_bytes(tmp_path, 'ok.mcap', data)

    def copying_walk(records):
        raise AssertionError('the scan copied payloads out of a chunk')
    monkeypatch.setattr(mcap_scan, 'iter_chunk_messages', copying_walk)
    scan = mcap_scan.scan_file(tmp_path / 'ok.mcap')
    assert scan.complete and scan.counts == expected.counts
    assert [(c.start_ns, c.end_ns) for c in scan.chunks] == \
        [(c.start_ns, c.end_ns) for c in expected.chunks]
