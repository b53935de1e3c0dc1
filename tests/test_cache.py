"""`mpp.cache`: an entry that is not intact reads as a miss; a foreign folder is refused."""

from __future__ import annotations

import errno
import hashlib
import os

import pytest

from mpp.cache import MARKER, Cache
from mpp.errors import OutputError


@pytest.fixture
def cache(tmp_path) -> Cache:
    """An empty cache in a folder that does not exist yet."""
    return Cache(tmp_path / "cache")


def entry(cache: Cache, key: str):
    return cache.root / f"{key}.entry"


def test_put_then_get_returns_the_payload(cache):
    """A stored payload comes back; a key never stored is a miss."""
    key = Cache.key(b"instance", "distance_nm,makespan_h")
    assert cache.get(key) is None
    cache.put(key, b'{"points": []}')
    assert cache.get(key) == b'{"points": []}'
    assert cache.get(Cache.key(b"other")) is None
    assert sorted(os.listdir(cache.root)) == [MARKER, f"{key}.entry"]


def test_the_entry_format_is_header_then_payload(cache):
    """Hand-checked bytes: format, key and the payload's SHA-256, then the payload."""
    key = Cache.key("a")
    cache.put(key, b"abc")
    digest = "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    assert hashlib.sha256(b"abc").hexdigest() == digest
    assert entry(cache, key).read_bytes() == f"mpp-cache/1 {key} {digest}\n".encode() + b"abc"


def test_keys_separate_their_parts():
    """('ab', 'c') and ('a', 'bc') are different contents, so different keys."""
    assert Cache.key("ab", "c") != Cache.key("a", "bc")
    assert Cache.key("a", b"b") == Cache.key(b"a", "b")


@pytest.mark.parametrize("damage", ["flip", "truncate", "header_only", "empty", "other_key",
                                    "link"])
def test_a_damaged_entry_reads_as_a_miss_and_put_repairs_it(cache, tmp_path, damage):
    """A flipped byte, a half-written file, a missing payload, an empty file, an entry
    copied under another key's name, a link: all misses; `put` writes it whole again."""
    key, other = Cache.key("front"), Cache.key("other")
    cache.put(key, b"payload bytes")
    cache.put(other, b"payload bytes")
    path = entry(cache, key)
    raw = path.read_bytes()
    if damage == "flip":
        path.write_bytes(raw[:-1] + bytes([raw[-1] ^ 1]))
    elif damage == "truncate":
        path.write_bytes(raw[:-3])
    elif damage == "header_only":
        path.write_bytes(raw.split(b"\n")[0])
    elif damage == "empty":
        path.write_bytes(b"")
    elif damage == "other_key":
        path.write_bytes(entry(cache, other).read_bytes())
    else:
        (tmp_path / "elsewhere").write_bytes(raw)
        path.unlink()
        path.symlink_to(tmp_path / "elsewhere")
    assert cache.get(key) is None
    cache.put(key, b"payload bytes")
    assert cache.get(key) == b"payload bytes" and not path.is_symlink()
    if damage == "link":
        assert (tmp_path / "elsewhere").read_bytes() == raw


def test_a_key_that_is_not_a_digest_is_refused(cache):
    """A key cannot name a path outside the cache."""
    with pytest.raises(OutputError, match="not a SHA-256"):
        cache.put("../../etc/passwd", b"x")
    with pytest.raises(OutputError, match="not a SHA-256"):
        cache.get("A" * 64)


def test_a_non_empty_folder_without_the_marker_is_refused(tmp_path):
    """Someone else's folder is never written into; an empty one is claimed."""
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("mine")
    with pytest.raises(OutputError, match="not an mpp cache"):
        Cache(tmp_path / "mine").put(Cache.key("x"), b"x")
    assert os.listdir(tmp_path / "mine") == ["notes.txt"]
    (tmp_path / "empty").mkdir()
    Cache(tmp_path / "empty").put(Cache.key("x"), b"x")
    assert (tmp_path / "empty" / MARKER).is_file()


def test_entries_in_an_unmarked_folder_are_misses(cache):
    """Without the marker the folder is not the cache's, whatever it holds."""
    key = Cache.key("x")
    cache.put(key, b"x")
    (cache.root / MARKER).unlink()
    assert cache.get(key) is None


def test_a_link_or_a_file_as_the_cache_folder_is_refused(tmp_path):
    """The cache folder itself is never a link (followed out) or a file."""
    (tmp_path / "real").mkdir()
    (tmp_path / "link").symlink_to("real")
    with pytest.raises(OutputError, match="symbolic link"):
        Cache(tmp_path / "link").put(Cache.key("x"), b"x")
    (tmp_path / "file").write_text("mine")
    with pytest.raises(OutputError, match="is a file"):
        Cache(tmp_path / "file").put(Cache.key("x"), b"x")
    assert os.listdir(tmp_path / "real") == [] and (tmp_path / "file").read_text() == "mine"


def test_a_failing_write_keeps_the_old_entry_and_leaves_no_temporary(cache, monkeypatch):
    """A full disk during `put`: one OutputError line; the earlier entry still reads."""
    key = Cache.key("x")
    cache.put(key, b"old")

    def full(self, data):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr("pathlib.Path.write_bytes", full)
    with pytest.raises(OutputError, match="No space left"):
        cache.put(key, b"new")
    monkeypatch.undo()
    assert cache.get(key) == b"old"
    assert sorted(os.listdir(cache.root)) == [MARKER, f"{key}.entry"]
