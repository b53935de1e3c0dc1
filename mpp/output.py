"""Where mpp writes: files atomically, folders whole and sealed, nothing lost.

A file is written under a temporary name beside it and renamed into place
(`atomic_file`). A folder is built in a staging folder beside its target, sealed with
`MANIFEST` (the format version and every file it holds with its SHA-256) and renamed
into place (`write_folder`), so it appears complete or not at all.

An existing folder is replaced only with ``force``, only when it carries a valid
manifest, and only when it holds nothing mpp did not write: a file, subfolder or
symbolic link the manifest does not list, or a listed file whose bytes changed, makes
the run refuse and change nothing (`foreign_entries`). Symbolic links are never
followed: inside a folder a link is foreign, and an output path that is a link is
refused. Every failure is one `OutputError` line; no staging folder, temporary file or
newly made parent folder is left behind.
"""

from __future__ import annotations

import errno
import hashlib
import json
import os
import shutil
import stat
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager, suppress
from pathlib import Path, PurePosixPath

from mpp.errors import OutputError

MANIFEST = ".mpp-output"
OUTPUT_FORMAT = "mpp-output/1"
_TAKEN = (errno.EEXIST, errno.ENOTEMPTY, errno.ENOTDIR, errno.EISDIR)  # rename: target there


# ----------------------------------------------------------------------------- files

@contextmanager
def atomic_file(path: str | os.PathLike, *, force: bool = True) -> Iterator[Path]:
    """A temporary path beside ``path``, renamed onto it when the block ends without error.

    Refuses an existing ``path`` unless ``force``; an existing link is replaced, not
    followed. Any `OSError` (full disk, no permission) becomes one `OutputError` line.
    """
    path = Path(path)
    check_file(path, force=force)
    made = _make_parents(path.parent)
    tmp: Path | None = None
    try:
        fd, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        os.close(fd)
        tmp = Path(name)
        yield tmp
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
        tmp = made = None
    except OSError as exc:
        raise _cannot_write(path, exc) from None
    finally:
        if tmp is not None:
            tmp.unlink(missing_ok=True)
        _remove_made(made)


def check_file(path: str | os.PathLike, *, force: bool) -> None:
    """Raise `OutputError` unless ``path`` can be written as a file (before any work)."""
    path = Path(path)
    st = _lstat(path)
    if st is None:
        _check_parents(path)
    elif stat.S_ISDIR(st.st_mode):
        raise OutputError(f"{path}: is a folder, not a file; give a file name")
    elif not force:
        raise OutputError(f"{path}: exists already (use --force to overwrite)")
    elif not os.access(path.parent, os.W_OK | os.X_OK):
        raise OutputError(f"{path.parent}: folder not writable")


# --------------------------------------------------------------------------- folders

def write_folder(path: str | os.PathLike, fill: Callable[[Path], None], *,
                 force: bool = False) -> list[Path]:
    """Run ``fill(staging)`` on an empty staging folder, seal it and put it at ``path``.

    ``path`` may be absent or an empty folder; with ``force`` it may also be an mpp
    folder holding only what mpp wrote, which is then replaced. Returns the files
    written, relative to ``path`` (the manifest aside).
    """
    target = _absolute(path)
    check_folder(target, force=force)
    made = _make_parents(target.parent)
    staging: Path | None = None
    try:
        staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".staging",
                                        dir=target.parent))
        fill(staging)
        files = _seal(staging)
        _publish(staging, target, force=force)
        staging = made = None
    except OSError as exc:
        raise _cannot_write(target, exc) from None
    finally:
        if staging is not None:
            shutil.rmtree(staging, ignore_errors=True)
        _remove_made(made)
    return [Path(f) for f in files]


def check_folder(path: str | os.PathLike, *, force: bool) -> None:
    """Raise `OutputError` unless `write_folder` may write ``path`` (before any work)."""
    given, target = Path(path), _absolute(path)
    if target.parent == target:
        raise OutputError(f"{path}: the root folder cannot be an output folder")
    real, cwd = Path(os.path.realpath(target)), Path.cwd()
    if cwd == real or real in cwd.parents:
        raise OutputError(f"{path}: is the current folder or holds it; "
                          "give a new folder, or run mpp from elsewhere")
    st = _lstat(target)
    if st is None:
        _check_parents(given)
        return
    if stat.S_ISLNK(st.st_mode):
        raise OutputError(f"{path}: is a symbolic link; give the folder it points to")
    if not stat.S_ISDIR(st.st_mode):
        raise OutputError(f"{path}: is a file, not a folder; give a folder name")
    if not os.access(target.parent, os.W_OK | os.X_OK):
        raise OutputError(f"{target.parent}: folder not writable")
    _inspect(target, given, force=force)


def read_manifest(folder: str | os.PathLike) -> dict[str, str] | None:
    """The files a sealed folder lists (relative POSIX path to SHA-256), or None when
    ``folder`` carries no valid manifest (absent, a link, malformed, unsafe paths)."""
    try:
        data = json.loads(read_nofollow(Path(folder) / MANIFEST))
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("format") != OUTPUT_FORMAT:
        return None
    files = data.get("files")
    if not isinstance(files, dict) or not all(
            _safe_relative(p) and isinstance(h, str) and len(h) == 64 for p, h in files.items()):
        return None
    return files


def foreign_entries(folder: str | os.PathLike, files: dict[str, str]) -> list[str]:
    """What mpp did not write in ``folder``, given its manifest ``files``: entries not
    listed, links and other non-files, listed files whose bytes changed. Links are not
    followed; a foreign subfolder is named once (``name/``), not descended."""
    folders = {str(parent) for p in files for parent in PurePosixPath(p).parents}
    foreign = []
    for rel, entry in _walk(Path(folder), lambda rel: rel in folders):
        if entry.is_dir(follow_symlinks=False):
            if rel not in folders:
                foreign.append(f"{rel}/")
        elif not entry.is_file(follow_symlinks=False):
            foreign.append(rel)
        elif rel == MANIFEST:
            continue
        elif rel not in files:
            foreign.append(rel)
        elif sha256(entry.path) != files[rel]:
            foreign.append(f"{rel} (changed)")
    return foreign


def sha256(path: str | os.PathLike) -> str:
    """The SHA-256 of a file's bytes (hex), not following a link."""
    return hashlib.sha256(read_nofollow(Path(path))).hexdigest()


def read_nofollow(path: str | os.PathLike) -> bytes:
    """The bytes of the file ``path``; `OSError` if it is a link (never followed)."""
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0))
    with os.fdopen(fd, "rb") as handle:
        return handle.read()


# -------------------------------------------------------------------------- internal

def _seal(staging: Path) -> list[str]:
    """Write the manifest of everything in ``staging``; return the files it lists."""
    files = {}
    for rel, entry in _walk(staging, lambda rel: True):
        if entry.is_file(follow_symlinks=False):
            files[rel] = sha256(entry.path)
        elif not entry.is_dir(follow_symlinks=False):
            raise OutputError(f"{rel}: mpp output folders hold only files and folders")
    with atomic_file(staging / MANIFEST) as tmp:
        tmp.write_text(json.dumps({"format": OUTPUT_FORMAT, "files": files}, indent=1,
                                  sort_keys=True) + "\n", encoding="utf-8")
    os.chmod(staging, 0o777 & ~_umask())
    return sorted(files)


def _publish(staging: Path, target: Path, *, force: bool) -> None:
    """Rename ``staging`` onto ``target``, replacing an empty folder, or with ``force`` a
    sealed one whose files alone are then removed. The old folder is moved aside before
    it is inspected, so no other writer changes it under the inspection; another writer
    changing ``target`` meanwhile makes this fail cleanly, never mix the two."""
    st = _lstat(target)
    if st is not None and stat.S_ISDIR(st.st_mode) and _empty(target):
        st = None  # rename replaces an empty folder atomically
    if st is None:
        try:
            os.rename(staging, target)
        except OSError as exc:
            if exc.errno in _TAKEN:
                raise _changed_meanwhile(target) from None
            raise
        return
    if not force or not stat.S_ISDIR(st.st_mode):  # appeared, or became a file, meanwhile
        check_folder(target, force=force)  # says why
        raise _changed_meanwhile(target)
    aside = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".old", dir=target.parent))
    try:
        os.rename(target, aside)
    except FileNotFoundError:
        aside.rmdir()
        raise _changed_meanwhile(target) from None
    try:
        files = _inspect(aside, target, force=True)
    except OutputError:
        try:
            os.rename(aside, target)
        except OSError:
            raise OutputError(f"{target}: changed by another process while mpp was writing; "
                              f"the earlier folder is kept as {aside}") from None
        raise
    try:
        os.rename(staging, target)
    except OSError as exc:
        if exc.errno not in _TAKEN:
            with suppress(OSError):
                os.rename(aside, target)
            raise
        _remove_listed(aside, files)  # another run's complete folder took its place
        raise _changed_meanwhile(target) from None
    _remove_listed(aside, files)


def _inspect(folder: Path, shown: str | os.PathLike, *, force: bool) -> dict[str, str]:
    """The manifest of ``folder`` (shown to the user as ``shown``), {} when it is empty;
    raise `OutputError` unless it may be replaced: empty, or with ``force`` sealed and
    holding only what mpp wrote, every folder in it writable.

    Other mpp runs only ever rename whole folders, so a refusal while ``folder`` was
    moved away or replaced is reported as that change, not as a flaw of either folder.
    """
    before = _lstat(folder)
    if before is None:
        raise _changed_meanwhile(Path(shown))
    try:
        return _inspect_in_place(folder, shown, force=force)
    except (OutputError, FileNotFoundError):
        now = _lstat(folder)
        if now is None or not os.path.samestat(before, now):
            raise _changed_meanwhile(Path(shown)) from None
        raise


def _inspect_in_place(folder: Path, shown: str | os.PathLike, *,
                      force: bool) -> dict[str, str]:
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OutputError(f"{shown}: folder not writable")
    if _empty(folder):
        return {}
    if not force:
        raise OutputError(f"{shown}: exists already (use --force to replace an mpp output "
                          "folder)")
    files = read_manifest(folder)
    if files is None:
        raise OutputError(f"{shown}: not empty and not an mpp output folder (no valid "
                          f"{MANIFEST}); give a new or empty folder")
    foreign = foreign_entries(folder, files)
    if foreign:
        listed = ", ".join(foreign[:3]) + (", ..." if len(foreign) > 3 else "")
        one = len(foreign) == 1
        raise OutputError(f"{shown}: holds {len(foreign)} entr{'y' if one else 'ies'} mpp "
                          f"did not write ({listed}); move {'it' if one else 'them'} out, "
                          "or give another folder")
    for sub, _, _ in os.walk(folder):
        if not os.access(sub, os.W_OK | os.X_OK):
            raise OutputError(f"{Path(shown) / Path(sub).relative_to(folder)}: "
                              "folder not writable")
    return files


def _remove_listed(folder: Path, files: dict[str, str]) -> None:
    """Delete the listed files and the manifest, then the folders left empty."""
    for rel in (*files, MANIFEST):
        with suppress(FileNotFoundError):
            os.unlink(folder / rel)
    for sub in sorted({p for rel in files for p in (folder / rel).parents
                       if folder in p.parents}, key=lambda p: -len(p.parts)):
        with suppress(OSError):
            sub.rmdir()
    with suppress(OSError):  # not empty only if written into during the last microseconds
        folder.rmdir()


def _walk(folder: Path, descend: Callable[[str], bool],
          prefix: str = "") -> Iterator[tuple[str, os.DirEntry]]:
    """Every entry under ``folder`` as (relative POSIX path, entry), links not followed;
    a folder's contents only when ``descend(its path)``."""
    with os.scandir(folder) as entries:
        for entry in sorted(entries, key=lambda e: e.name):
            rel = f"{prefix}{entry.name}"
            yield rel, entry
            if entry.is_dir(follow_symlinks=False) and descend(rel):
                yield from _walk(Path(entry.path), descend, f"{rel}/")


def _empty(folder: Path) -> bool:
    """Whether ``folder`` holds nothing (or is gone, moved away by another run)."""
    try:
        with os.scandir(folder) as entries:
            return next(entries, None) is None
    except FileNotFoundError:
        return True


def _safe_relative(rel: object) -> bool:
    """Whether a manifest path stays inside its folder: relative, no ``.``/``..``."""
    if not isinstance(rel, str) or not rel or rel == MANIFEST or "\0" in rel:
        return False
    return all(part not in ("", ".", "..") for part in rel.split("/"))


def _lstat(path: Path) -> os.stat_result | None:
    """The link's own status, or None when nothing is at ``path`` (or cannot be)."""
    try:
        return os.lstat(path)
    except (FileNotFoundError, NotADirectoryError):
        return None


def _check_parents(path: Path) -> None:
    """The nearest existing ancestor of ``path`` must be a writable folder."""
    for parent in path.parents:
        if os.path.lexists(parent):
            if not parent.is_dir():
                raise OutputError(f"{path}: {parent} is not a folder")
            if not os.access(parent, os.W_OK | os.X_OK):
                raise OutputError(f"{parent}: folder not writable")
            return


def _make_parents(folder: Path) -> Path | None:
    """Create ``folder`` and its missing parents; return the topmost one made."""
    missing = [p for p in (folder, *folder.parents) if not os.path.lexists(p)]
    if not missing:
        return None
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise _cannot_write(folder, exc) from None
    return missing[-1]


def _remove_made(top: Path | None) -> None:
    """Undo `_make_parents` after a failure: remove the folders it made, if still empty."""
    if top is None:
        return
    for folder, _, _ in sorted(os.walk(top), key=lambda w: -len(Path(w[0]).parts)):
        with suppress(OSError):
            os.rmdir(folder)


def _absolute(path: str | os.PathLike) -> Path:
    return Path(os.path.abspath(path))


def _umask() -> int:
    mask = os.umask(0o22)
    os.umask(mask)
    return mask


def _cannot_write(path: Path, exc: OSError) -> OutputError:
    return OutputError(f"{path}: cannot write ({exc.strerror or exc})")


def _changed_meanwhile(target: Path) -> OutputError:
    return OutputError(f"{target}: changed by another process while mpp was writing "
                       "(another run?); nothing was replaced, run again")
