# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
fast_mcap.FastWriter: its files are byte for byte those of the mcap library's own Writer.

For any messages, chunk sizes and compressions (the library's Writer is the reference), and
the library's readers read them back.
"""
import io

from footstep_planner.bags.fast_mcap import FastWriter
from hypothesis import given, settings
from hypothesis import strategies as st
from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer
import pytest

message = st.tuples(st.integers(0, 2), st.integers(0, 2 ** 63 - 1), st.binary(max_size=300),
                    st.integers(0, 2 ** 63 - 1), st.integers(0, 2 ** 32 - 1))


def _write(cls, messages, cuts=None, **kwargs) -> bytes:
    """
    Return the bytes ``cls`` writes for ``messages``.

    One ``add_message`` each, or with ``cuts`` in ``add_messages`` batches split at those
    indices.
    """
    out = io.BytesIO()
    writer = cls(out, **kwargs)
    writer.start(profile='ros2', library='test')
    schema = writer.register_schema('std_msgs/msg/String', 'ros2msg', b'string data')
    channels = [writer.register_channel(f'/t{i}', 'cdr', schema, {'k': str(i)})
                for i in range(3)]
    records = [(channels[i], log_ns, data, pub_ns, seq)
               for i, log_ns, data, pub_ns, seq in messages]
    if cuts is None:
        for record in records:
            writer.add_message(*record)
    else:
        bounds = sorted({0, len(records), *(c % (len(records) + 1) for c in cuts)})
        for a, b in zip(bounds, bounds[1:]):
            writer.add_messages(records[a:b])
    writer.finish()
    return out.getvalue()


@settings(max_examples=60, deadline=None)
@given(st.lists(message, max_size=60), st.sampled_from([64, 1000, 1 << 20]),
       st.sampled_from([CompressionType.NONE, CompressionType.ZSTD, CompressionType.LZ4]))
def test_same_bytes_as_the_library(messages, chunk_size, compression):
    kwargs = {'chunk_size': chunk_size, 'compression': compression}
    fast = _write(FastWriter, messages, **kwargs)
    assert fast == _write(Writer, messages, **kwargs)
    got = [(c.topic, m.log_time, m.publish_time, m.sequence, m.data)
           for _, c, m in make_reader(io.BytesIO(fast)).iter_messages(log_time_order=False)]
    assert got == [(f'/t{i}', log_ns, pub_ns, seq, data)
                   for i, log_ns, data, pub_ns, seq in messages]


def test_unchunked_files_use_the_library_path():
    messages = [(0, 5, b'abc', 6, 1), (1, 4, b'', 4, 2)]
    writer = FastWriter(io.BytesIO(), use_chunking=False)
    assert not writer._fast
    assert _write(FastWriter, messages, use_chunking=False) == \
        _write(Writer, messages, use_chunking=False)


@pytest.mark.parametrize('compression', [CompressionType.ZSTD, CompressionType.NONE])
def test_the_fast_path_is_taken(compression):
    assert FastWriter(io.BytesIO(), compression=compression)._fast


@settings(max_examples=60, deadline=None)
@given(st.lists(message, max_size=60), st.lists(st.integers(0, 60), max_size=4),
       st.sampled_from([64, 1000, 1 << 20]),
       st.sampled_from([CompressionType.NONE, CompressionType.ZSTD]),
       st.booleans())
def test_batches_give_the_same_bytes_as_the_library(messages, cuts, chunk_size,
                                                    compression, chunking):
    kwargs = {'chunk_size': chunk_size, 'compression': compression,
              'use_chunking': chunking}
    assert _write(FastWriter, messages, cuts, **kwargs) == _write(Writer, messages, **kwargs)
