# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The planner's five inputs read straight from their CDR bytes, without rclpy messages.

A bag replay would spend most of its time building rclpy message objects only to read a
dozen numbers out of them (the costs are in the design note doc/design/bags_demo.md). These
functions take the serialised bytes (as a bag stores them) and return our sample types, with
exactly the validation, results and ``AdapterError`` texts of the message adapters in
:mod:`msg_adapters.inputs` (a property test checks this against ``rclpy`` serialisation).

Only the common case is handled here: little-endian plain CDR (encapsulation ``00 01``,
what rmw_fastrtps and rosbag2 write), well formed, strings ASCII/UTF-8 with a terminating
NUL. For anything else (big-endian, XCDR2, truncated or odd bytes) a decoder returns None
and the caller takes the rclpy path, which then decodes it, or fails, as it always did.

Layout (OMG CDR, alignment counted from the end of the 4-byte encapsulation header):
``Header`` = int32 sec, uint32 nanosec, string frame_id (uint32 length incl. NUL, bytes);
float64 fields align to 8; a sequence is a uint32 count then its elements, a float64
sequence aligned to 8 only if it is not empty (Fast CDR's rule).
"""
from __future__ import annotations

import struct
from typing import Any, Callable

from footstep_planner.types import ComState, JointStateSample, WrenchSample, ZmpSample
from msg_adapters import inputs
from msg_adapters.errors import AdapterError, require_finite
import numpy as np

_ORIGIN = 4                       # CDR alignment starts after the encapsulation header
_LITTLE_ENDIAN_CDR = b'\x00\x01'
_STAMP = struct.Struct('<iI')
_U32 = struct.Struct('<I')
_VEC3 = struct.Struct('<3d')
_TWO_VEC3 = struct.Struct('<6d')
_DOUBLES = {3: _VEC3, 6: _TWO_VEC3}
#: Odometry after child_frame_id: pose (position 3, orientation 4, covariance 36) then twist
#: (linear 3, angular 3, covariance 36), all float64
_ODOM_DOUBLES = 85
_ODOM_LINEAR = 43 * 8             # byte offset of twist.twist.linear in that block


class _Unusual(Exception):
    """Bytes this fast reader does not handle; the caller falls back to rclpy."""


def _align8(pos: int) -> int:
    return pos + (-(pos - _ORIGIN) & 7)


#: CDR string bytes (with their NUL) -> the str they decode to: frame ids and joint names
#: repeat in every message, so a dict look-up replaces checking and decoding them again
_STRINGS: dict = {}
_STRINGS_MAX = 256


def _string(data: bytes, pos: int) -> tuple:
    """(str, position after it) of a CDR string at ``pos`` (aligned to 4 first)."""
    pos = (pos + 3) & ~3          # the origin is 4, so absolute and relative 4-alignment agree
    if pos + 4 > len(data):
        raise _Unusual
    (n,) = _U32.unpack_from(data, pos)
    start, end = pos + 4, pos + 4 + n
    raw = data[start:end]
    if type(raw) is not bytes:    # memoryview, bytearray: not hashable as they are
        raw = bytes(raw)
    if len(raw) == n:             # not cut short by the end of the data
        text = _STRINGS.get(raw)
        if text is not None:
            return text, end
    if n == 0 or end > len(data) or data[end - 1] != 0:
        raise _Unusual
    if b'\x00' in raw[:-1]:      # embedded NUL: leave the exact semantics to rclpy
        raise _Unusual
    try:
        text = raw[:-1].decode('utf-8')
    except UnicodeDecodeError:
        raise _Unusual from None
    if len(_STRINGS) < _STRINGS_MAX:
        _STRINGS[bytes(raw)] = text
    return text, end


#: the last joint-name block read: (count, its bytes, names) -- a robot sends the same names
#: in every message, so one bytes comparison replaces decoding them again
_last_names = (-1, b'', (), True)


def _names(data: bytes, pos: int, count: int) -> tuple:
    """Return (names, position after them, all different?) of ``count`` CDR strings at ``pos``."""
    global _last_names
    last_count, block, names, unique = _last_names
    if count == last_count and data[pos:pos + len(block)] == block:
        return names, pos + len(block), unique
    start, out = pos, []
    for _ in range(count):
        name, pos = _string(data, pos)
        out.append(name)
    names = tuple(out)
    unique = len(set(names)) == len(names)
    # the block ends at a string's end; the next field aligns itself, so no padding in it
    _last_names = (count, bytes(data[start:pos]), names, unique)
    return names, pos, unique


def _header(data: bytes) -> tuple:
    """(stamp s, frame_id, position after the header) of a message starting with a Header."""
    if len(data) < 12 or data[:2] != _LITTLE_ENDIAN_CDR:
        raise _Unusual
    sec, nanosec = _STAMP.unpack_from(data, _ORIGIN)
    frame_id, pos = _string(data, _ORIGIN + 8)
    # the same float as msg_adapters.stamps.time_to_s on the decoded message
    return sec + nanosec * 1e-9, frame_id, pos


def _vec3(what: str, x: float, y: float, z: float) -> np.ndarray:
    if (x - x) + (y - y) + (z - z) == 0.0:   # NaN unless all three are finite
        return np.array((x, y, z))
    return require_finite(what, (x, y, z))   # raises, with the adapter's message


def _float_array(what: str, data: bytes, n: int, start: int) -> np.ndarray:
    """Own float64 copy of ``n`` doubles at ``start``; AdapterError if any is not finite."""
    arr = np.frombuffer(data, '<f8', n, start).astype(np.float64)
    total = float(arr.sum())
    if total - total == 0.0:  # NaN if any entry is NaN/inf (or the sum overflowed)
        return arr
    return require_finite(what, arr)  # the adapter's check and message


def _doubles(data: bytes, pos: int, count: int) -> tuple:
    """Return (the ``count`` float64 fields at ``pos`` as a tuple, the position after them)."""
    pos = _align8(pos)
    end = pos + 8 * count
    if end > len(data):
        raise _Unusual
    return _DOUBLES[count].unpack_from(data, pos), end


def _sequence_end(data: bytes, pos: int, item_size: int) -> tuple:
    """(count, start, end) of a sequence of ``item_size``-byte numbers at ``pos``."""
    pos = (pos + 3) & ~3
    if pos + 4 > len(data):
        raise _Unusual
    (n,) = _U32.unpack_from(data, pos)
    start = pos + 4
    if n and item_size == 8:
        start = _align8(start)
    end = start + n * item_size
    if end > len(data):
        raise _Unusual
    return n, start, end


# --- layouts seen before -----------------------------------------------------------------
# A robot sends the same frame ids in every message, so a message type's fields sit at the
# same offsets every time. After one full read, a layout is kept: the message length, the
# bytes from the header's frame id to the end of its strings (compared, not parsed), and
# one Struct that reads the stamp and the fields needed. Bytes that differ in any way take
# the full read again (which may then add their layout).
_LAYOUTS: dict = {}       # (reader, message length) -> [(strings bytes, Struct, extra)]
_LAYOUTS_MAX = 64


def _known_layout(kind: str, data: bytes):
    """(Struct, extra) of a kept layout that ``data`` has, or None."""
    entries = _LAYOUTS.get((kind, len(data)))
    if entries and data[:2] == _LITTLE_ENDIAN_CDR:
        for strings, fields, extra in entries:
            if data[12:12 + len(strings)] == strings:
                return fields, extra
    return None


def _keep_layout(kind: str, data: bytes, strings_end: int, offsets: tuple, extra) -> None:
    """
    Keep the layout of ``data`` (fully read and valid) for the next message of its shape.

    Its strings end at ``strings_end``; the fields wanted are 3 float64 at each of
    ``offsets`` (ascending).
    """
    if len(_LAYOUTS) >= _LAYOUTS_MAX:
        return
    fmt, at = '<iI', _ORIGIN + 8
    for offset in offsets:
        fmt += f'{offset - at}x3d'
        at = offset + 24
    entries = _LAYOUTS.setdefault((kind, len(data)), [])
    if len(entries) < 4:
        entries.append((bytes(data[12:strings_end]), struct.Struct(fmt), extra))


# --- the five inputs ----------------------------------------------------------------------

def com_state_from_cdr(data: bytes) -> ComState | None:
    """
    Read a ComState from ``nav_msgs/Odometry`` CDR bytes, as ``odometry_to_com_state`` does.

    Returns:
        The sample, or None for bytes this reader does not handle (use rclpy).

    Raises:
        AdapterError: as ``odometry_to_com_state``, with the same text.

    """
    known = _known_layout('odom', data)
    if known is not None:
        sec, nanosec, px, py, pz, vx, vy, vz = known[0].unpack_from(data, _ORIGIN)
        return ComState(stamp_s=sec + nanosec * 1e-9,
                        position=_vec3('com_state.pose.position', px, py, pz),
                        velocity=_vec3('com_state.twist.linear', vx, vy, vz))
    try:
        stamp_s, _, pos = _header(data)
        child, strings_end = _string(data, pos)
        pos = _align8(strings_end)
        if pos + 8 * _ODOM_DOUBLES > len(data):
            raise _Unusual
    except (_Unusual, struct.error):
        return None
    if child != inputs.COM_CHILD_FRAME:
        raise AdapterError(f"com_state: child_frame_id is '{child}', "
                           f"expected '{inputs.COM_CHILD_FRAME}'")
    position = _vec3('com_state.pose.position', *_VEC3.unpack_from(data, pos))
    velocity = _vec3('com_state.twist.linear', *_VEC3.unpack_from(data, pos + _ODOM_LINEAR))
    _keep_layout('odom', data, strings_end, (pos, pos + _ODOM_LINEAR), None)
    return ComState(stamp_s=stamp_s, position=position, velocity=velocity)


def zmp_from_cdr(data: bytes) -> ZmpSample | None:
    """
    Read a ZmpSample from ``geometry_msgs/PointStamped`` CDR bytes, as ``point_to_zmp`` does.

    Returns:
        The sample, or None for bytes this reader does not handle (use rclpy).

    Raises:
        AdapterError: as ``point_to_zmp``, with the same text.

    """
    known = _known_layout('zmp', data)
    if known is not None:
        sec, nanosec, x, y, z = known[0].unpack_from(data, _ORIGIN)
        return ZmpSample(stamp_s=sec + nanosec * 1e-9, position=_vec3('zmp.point', x, y, z))
    try:
        stamp_s, _, strings_end = _header(data)
        point, _ = _doubles(data, strings_end, 3)
    except (_Unusual, struct.error):
        return None
    sample = ZmpSample(stamp_s=stamp_s, position=_vec3('zmp.point', *point))
    _keep_layout('zmp', data, strings_end, (_align8(strings_end),), None)
    return sample


def wrench_from_cdr(data: bytes) -> WrenchSample | None:
    """
    Read a WrenchSample from ``geometry_msgs/WrenchStamped`` CDR bytes, as ``wrench_to_sample``.

    Returns:
        The sample, or None for bytes this reader does not handle (use rclpy).

    Raises:
        AdapterError: as ``wrench_to_sample``, with the same text.

    """
    known = _known_layout('wrench', data)
    if known is not None:
        fields, frame_id = known
        sec, nanosec, fx, fy, fz, tx, ty, tz = fields.unpack_from(data, _ORIGIN)
        return WrenchSample(stamp_s=sec + nanosec * 1e-9, frame_id=frame_id,
                            force=_vec3('wrench.force', fx, fy, fz),
                            torque=_vec3('wrench.torque', tx, ty, tz))
    try:
        stamp_s, frame_id, strings_end = _header(data)
        values, _ = _doubles(data, strings_end, 6)
    except (_Unusual, struct.error):
        return None
    sample = WrenchSample(stamp_s=stamp_s, frame_id=frame_id,
                          force=_vec3('wrench.force', *values[:3]),
                          torque=_vec3('wrench.torque', *values[3:]))
    start = _align8(strings_end)
    _keep_layout('wrench', data, strings_end, (start, start + 24), frame_id)
    return sample


def joint_state_from_cdr(data: bytes) -> JointStateSample | None:
    """
    Read a JointStateSample from JointState CDR bytes, as ``joint_state_to_sample`` does.

    Returns:
        The sample, or None for bytes this reader does not handle (use rclpy).

    Raises:
        AdapterError: as the adapter with ``require_velocity=True`` (the node's use).

    """
    known = _known_layout('joint', data)
    if known is not None:
        fields, (names, counts, pos_start, k) = known
        sec, nanosec, *found = fields.unpack_from(data, _ORIGIN)
        if found == counts:   # then every field is where it was
            n = counts[0]
            block = np.frombuffer(data, '<f8', k + n, pos_start).astype(np.float64)
            total = float(block.sum())
            if total - total == 0.0:
                return JointStateSample(stamp_s=sec + nanosec * 1e-9, names=names,
                                        positions=block[:n], velocities=block[k:k + n])
    try:
        stamp_s, _, pos = _header(data)
        pos = (pos + 3) & ~3
        if pos + 4 > len(data):
            raise _Unusual
        (count,) = _U32.unpack_from(data, pos)
        pos += 4
        if count > len(data):     # each name takes at least 5 bytes: garbage count
            raise _Unusual
        names, names_end, unique = _names(data, pos, count)
        n_pos, pos_start, pos_end = _sequence_end(data, names_end, 8)
        n_vel, vel_start, vel_end = _sequence_end(data, pos_end, 8)
        n_eff, _, _ = _sequence_end(data, vel_end, 8)   # unused, but must be there
    except (_Unusual, struct.error):
        return None
    n = len(names)
    if not unique:
        raise AdapterError(f'joint_states: duplicate joint names in {list(names)}')
    if n_pos != n:
        raise AdapterError(f'joint_states: {n} names but {n_pos} positions')
    if n and n_vel == n:
        # one copy and one finiteness check for both arrays: the bytes between them (the
        # velocity count and padding) read as a double are finite unless the padding is
        # odd, which then takes the two separate checks below
        k = (vel_start - pos_start) // 8
        block = np.frombuffer(data, '<f8', k + n, pos_start).astype(np.float64)
        total = float(block.sum())
        if total - total == 0.0:
            _keep_joint_layout(data, names_end, (pos_end, vel_end), [n_pos, n_vel, n_eff],
                               (names, pos_start, k))
            return JointStateSample(stamp_s=stamp_s, names=names, positions=block[:n],
                                    velocities=block[k:k + n])
    positions = _float_array('joint_states.position', data, n_pos, pos_start)
    if n_vel != n:
        raise AdapterError(f'joint_states: {n} names but {n_vel} velocities')
    velocities = _float_array('joint_states.velocity', data, n_vel, vel_start)
    return JointStateSample(stamp_s=stamp_s, names=names, positions=positions.reshape(n),
                            velocities=velocities.reshape(n))


def _keep_joint_layout(data: bytes, names_end: int, ends: tuple, counts: list,
                       extra: tuple) -> None:
    """
    Keep a JointState layout for the next message of its shape.

    Its three sequence counts are read (and compared with ``counts``) at the 4-aligned
    offsets after ``names_end`` and ``ends``.
    """
    if len(_LAYOUTS) >= _LAYOUTS_MAX:
        return
    fmt, at = '<iI', _ORIGIN + 8
    for end in (names_end, *ends):
        offset = (end + 3) & ~3
        fmt += f'{offset - at}xI'
        at = offset + 4
    names, pos_start, k = extra
    entries = _LAYOUTS.setdefault(('joint', len(data)), [])
    if len(entries) < 4:
        entries.append((bytes(data[12:names_end]), struct.Struct(fmt),
                        (names, counts, pos_start, k)))


def header_stamp_ns(data: bytes) -> int | None:
    """Return the header stamp (ns) of bytes that start with a Header; None if not LE CDR."""
    if len(data) < 12 or data[:2] != _LITTLE_ENDIAN_CDR:
        return None
    sec, nanosec = _STAMP.unpack_from(data, _ORIGIN)
    return sec * 1_000_000_000 + nanosec


#: message adapter -> the CDR reader that gives the same result from the message's bytes
CDR_READERS = {
    inputs.odometry_to_com_state: com_state_from_cdr,
    inputs.point_to_zmp: zmp_from_cdr,
    inputs.wrench_to_sample: wrench_from_cdr,
    inputs.joint_state_to_sample: joint_state_from_cdr,
}


def cdr_reader_for(convert) -> Callable[[bytes], Any] | None:
    """
    Return the CDR reader equivalent to the message adapter ``convert``.

    Args:
        convert: a message adapter of :mod:`msg_adapters.inputs` (called with its defaults).

    Returns:
        The reader (bytes -> sample, or None for bytes it does not handle), or None if the
        adapter has none.

    """
    return CDR_READERS.get(convert)
