"""A content-keyed cache on disk whose entries check their own bytes.

::

    cache = Cache("~/.cache/mpp/fronts")
    key = Cache.key(instance_bytes, "distance_nm,makespan_h")
    data = cache.get(key)              # None when absent, corrupt or half-written
    if data is None:
        data = compute()
        cache.put(key, data)

Each entry is one file, ``<key>.entry``: a header line with the format, the key and the
SHA-256 of the payload, then the payload. A damaged entry, one stored under another
key's name, or a link reads as a miss, so the caller recomputes and `put` replaces it.
The cache folder follows `mpp.output`'s rules: entries are written atomically, links
are not followed, and the folder is mpp's only when it carries `MARKER`: a non-empty
folder without it is refused, never written into.
"""

from __future__ import annotations

import hashlib
import os
import re
from pathlib import Path

from mpp.errors import OutputError
from mpp.output import atomic_file, check_folder, read_nofollow

MARKER = ".mpp-cache"
ENTRY_FORMAT = "mpp-cache/1"
_KEY = re.compile(r"[0-9a-f]{64}")


class Cache:
    """Bytes stored under content keys in the folder ``root``."""

    def __init__(self, root: str | os.PathLike) -> None:
        self.root = Path(root).expanduser()

    @staticmethod
    def key(*parts: bytes | str) -> str:
        """The key of ``parts`` (SHA-256; each part length-prefixed, so none can shift)."""
        digest = hashlib.sha256()
        for part in parts:
            data = part.encode("utf-8") if isinstance(part, str) else part
            digest.update(len(data).to_bytes(8, "big") + data)
        return digest.hexdigest()

    def get(self, key: str) -> bytes | None:
        """The payload stored under ``key``, or None when absent or not intact."""
        try:
            raw = read_nofollow(self._entry(key))
            if not (self.root / MARKER).is_file():
                return None
        except OSError:
            return None
        header, sep, payload = raw.partition(b"\n")
        expected = f"{ENTRY_FORMAT} {key} {hashlib.sha256(payload).hexdigest()}".encode()
        return payload if sep and header == expected else None

    def put(self, key: str, payload: bytes) -> None:
        """Store ``payload`` under ``key`` atomically, replacing any earlier entry."""
        path = self._entry(key)
        self._claim()
        header = f"{ENTRY_FORMAT} {key} {hashlib.sha256(payload).hexdigest()}\n".encode()
        with atomic_file(path) as tmp:
            tmp.write_bytes(header + payload)

    def _entry(self, key: str) -> Path:
        if not _KEY.fullmatch(key):
            raise OutputError(f"cache key {key!r}: not a SHA-256 hex digest (use Cache.key)")
        return self.root / f"{key}.entry"

    def _claim(self) -> None:
        """Make ``root`` the cache's folder, or refuse a folder that is someone else's."""
        marker = self.root / MARKER
        if marker.is_file() and not marker.is_symlink() and not self.root.is_symlink():
            return
        if self.root.is_dir() and not self.root.is_symlink() and any(os.scandir(self.root)):
            raise OutputError(f"{self.root}: not empty and not an mpp cache (no {MARKER}); "
                              "give a new or empty folder")
        check_folder(self.root, force=False)  # not a link, a file, or under a file
        with atomic_file(marker) as tmp:
            tmp.write_text(f"{ENTRY_FORMAT}\n", encoding="utf-8")
