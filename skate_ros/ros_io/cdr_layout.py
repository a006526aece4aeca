"""
CDR messages of one fixed layout, many at once: encoded once by mcap-ros2-support, then filled.

mcap-ros2-support encodes a message field by field in Python: some 40 µs a message, a
dozen messages a sample, so that a 20 s run's 4000 samples took 2 s, over a quarter of
the run's own CPU time (this way 0.3 s).
A message whose strings and array lengths are the same in every sample (frame names,
joint names, the transforms of a fixed set of links) has the same CDR layout in every
sample: only the numbers' bytes change. :class:`CdrLayout` has the library encode one
message whose numbers are distinct markers, finds each marker's place in the bytes, and
then writes each sample's numbers into a copy of those bytes with numpy. The bytes are
the library's: ``test/test_mcap.py`` checks them against its encoding of the same message.
"""

import io
from typing import Any, Callable, Dict, List, Mapping, Sequence

from mcap.reader import make_reader
from mcap_ros2.writer import Writer
import numpy as np

from skate_ros.ros_io.ros2_msgdefs import full_text

#: The kinds of number a layout fills: CDR's little-endian float64, int32, uint32.
KINDS = ('<f8', '<i4', '<u4')


def cdr_encode(msg_type: str, message: Mapping[str, Any]) -> bytes:
    """
    Return ``message`` (nested dicts of ``msg_type``'s fields) as mcap-ros2-support's CDR.

    Through its public writer: one message into an in-memory MCAP, read back.
    """
    buf = io.BytesIO()
    with Writer(buf) as writer:
        writer.write_message('/cdr', writer.register_msgdef(msg_type, full_text(msg_type)),
                             message, log_time=0)
    buf.seek(0)
    for _, _, record in make_reader(buf).iter_messages():
        return bytes(record.data)
    raise RuntimeError(f'mcap-ros2-support wrote no {msg_type} message')   # pragma: no cover


def _markers(kinds: Sequence[str]) -> List[float]:
    """Return one distinct marker value per number, valid for its kind."""
    out = []
    for k, kind in enumerate(kinds):
        if kind == '<f8':
            out.append(1.0e-300 * (1.0 + k / 4096.0))
        elif kind == '<i4':
            out.append(1_234_500_000 + k)
        elif kind == '<u4':
            out.append(987_600_000 + k)
        else:
            raise ValueError(f'a layout fills numbers of kinds {KINDS}, got {kind!r}')
    return out


class CdrLayout:
    """One message type's CDR bytes and the places of its numbers, for many samples."""

    def __init__(self, msg_type: str, make: Callable[[Sequence[Any]], Dict[str, Any]],
                 kinds: Sequence[str]) -> None:
        """
        Encode ``make(numbers)`` once with markers for ``numbers``; find where each goes.

        :param make: builds the message (nested dicts) from its numbers, in order; all
            else in it (strings, array lengths, constants) must not depend on them.
        :param kinds: each number's kind, one of :data:`KINDS`.
        :raises ValueError: when a number's place cannot be told from the bytes.
        """
        self.msg_type = msg_type
        markers = _markers(kinds)
        message = make([int(v) if kind != '<f8' else v for v, kind in zip(markers, kinds)])
        template = cdr_encode(msg_type, message)
        self.template = np.frombuffer(template, dtype=np.uint8)
        self.places = []
        for k, (value, kind) in enumerate(zip(markers, kinds)):
            pattern = np.array([value], dtype=kind).tobytes()
            at = template.find(pattern)
            if at < 0 or template.find(pattern, at + 1) >= 0:
                raise ValueError(f'{msg_type}: number {k} ({kind}) is not in the encoded '
                                 'message once')
            self.places.append((at, np.dtype(kind)))

    @property
    def size(self) -> int:
        """Return the message's size in bytes (the CDR header included)."""
        return len(self.template)

    def encode(self, numbers: np.ndarray) -> List[bytes]:
        """
        Return one message per row of ``numbers`` (samples × numbers, in ``make``'s order).

        Integers are given as floats that hold them exactly (|n| < 2⁵³).
        """
        numbers = np.asarray(numbers, dtype=float)
        n = len(numbers)
        if numbers.shape != (n, len(self.places)):
            raise ValueError(f'{self.msg_type}: expected {len(self.places)} numbers per '
                             f'sample, got shape {numbers.shape}')
        out = np.tile(self.template, (n, 1))
        for k, (at, dtype) in enumerate(self.places):
            column = numbers[:, k].astype(dtype)
            out[:, at:at + dtype.itemsize] = column.view(np.uint8).reshape(n, dtype.itemsize)
        data, size = out.tobytes(), self.size
        return [data[i * size:(i + 1) * size] for i in range(n)]
