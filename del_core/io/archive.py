"""A content-addressed archive of immutable models: each distinct model is kept once, compressed, and
decoded again on demand (the last few stay decoded).

For a history of many states that mostly repeat or share parts: a long run keeps one small blob per
*distinct* model instead of one live object per state, so its memory follows the number of distinct
states, not the run's length. The archive is for one process (its blobs are pickles of its own
objects, never read from elsewhere).

>>> from del_core.explicit.models import ModelBuilder
>>> archive = ModelArchive()
>>> m = ModelBuilder(["a"]).world("w1", "p").world("w2").partition("a", [["w1", "w2"]]).build()
>>> same = ModelBuilder(["a"]).world("w1", "p").world("w2").partition("a", [["w1", "w2"]]).build()
>>> key = archive.put(m)
>>> archive.put(same) == key, len(archive)
(True, 1)
>>> archive.get(key).holds("~K[a] p", "w1"), archive.get(key) is archive.get(key)
(True, True)
"""

from __future__ import annotations

import hashlib
import io
import pickle
import zlib
from collections import OrderedDict
from typing import Any

import numpy as np

__all__ = ["ModelArchive"]


class ModelArchive:
    """Models by content digest (``put`` returns the digest, ``get`` the model); ``decoded`` is how many
    models stay decoded, least recently used first out."""

    def __init__(self, decoded: int = 256) -> None:
        self._blobs: dict[bytes, bytes] = {}
        self._keys: dict[bytes, bytes] = {}
        self._decoded: OrderedDict[bytes, Any] = OrderedDict()
        self._limit = decoded
        self.raw_bytes = 0  # the pickles' total size, before compression (to report the ratio)

    def __len__(self) -> int:
        return len(self._blobs)

    @property
    def stored_bytes(self) -> int:
        """The compressed blobs' total size."""
        return sum(map(len, self._blobs.values()))

    def put(self, model: Any) -> bytes:
        """Archive ``model`` (once per content) and return its digest."""
        buffer = io.BytesIO()
        _Pickler(buffer, protocol=pickle.HIGHEST_PROTOCOL).dump(model)
        raw = buffer.getvalue()
        digest = hashlib.blake2b(raw, digest_size=16).digest()
        key = self._keys.setdefault(digest, digest)  # one digest object per content: callers keep many
        if key not in self._blobs:
            self._blobs[key] = zlib.compress(raw, 6)
            self.raw_bytes += len(raw)
        self._remember(key, model)
        return key

    def get(self, key: bytes) -> Any:
        """The model of ``key`` (decoded once while it stays among the recent ones)."""
        found = self._decoded.get(key)
        if found is not None:
            self._decoded.move_to_end(key)
            return found
        model = pickle.loads(zlib.decompress(self._blobs[key]))
        self._remember(key, model)
        return model

    def _remember(self, key: bytes, model: Any) -> None:
        self._decoded.setdefault(key, model)
        self._decoded.move_to_end(key)
        while len(self._decoded) > self._limit:
            self._decoded.popitem(last=False)


class _Pickler(pickle.Pickler):
    """Pickles plain numpy arrays as their dtype, shape and bytes (numpy's own reduction costs several times
    more for the many small arrays of a model); they come back read-only, as models keep them."""

    def reducer_override(self, obj: Any) -> Any:
        if type(obj) is np.ndarray and obj.flags.c_contiguous and not obj.dtype.hasobject:
            return _array, (obj.dtype.str, obj.shape, obj.tobytes())
        return NotImplemented


def _array(dtype: str, shape: tuple[int, ...], data: bytes) -> np.ndarray:
    return np.frombuffer(data, dtype=np.dtype(dtype)).reshape(shape)
