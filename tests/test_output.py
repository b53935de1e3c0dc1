"""`mpp.output`: sealed folders replace only what mpp wrote; failures leave nothing behind."""

from __future__ import annotations

import errno
import json
import multiprocessing
import os
import stat
import tempfile
from pathlib import Path

import pytest

import mpp.output
from mpp.errors import OutputError
from mpp.output import (
    MANIFEST,
    atomic_file,
    foreign_entries,
    read_manifest,
    sha256,
    write_folder,
)


def filler(tag: str, names: tuple[str, ...] = ("a.txt", "sub/b.txt", "sub/deep/c.txt")):
    """A ``fill`` that writes ``names``, each holding ``tag``."""
    def fill(folder: Path) -> None:
        for name in names:
            path = folder / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(tag)
    return fill


def assert_complete(folder: Path) -> dict[str, str]:
    """``folder`` is a sealed folder holding exactly its listed files; returns the list."""
    files = read_manifest(folder)
    assert files is not None
    assert foreign_entries(folder, files) == []
    on_disk = {str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file()}
    assert on_disk == {*files, MANIFEST}
    return files


def leftovers(parent: Path, *keep: str) -> list[str]:
    """Entries of ``parent`` other than ``keep``: staging folders, temporary files."""
    return sorted(e for e in os.listdir(parent) if e not in keep)


def test_a_new_folder_is_sealed_with_every_file_and_its_checksum(tmp_path):
    """The manifest lists each file with its SHA-256; the return value lists the same."""
    written = write_folder(tmp_path / "out", filler("one"))
    files = assert_complete(tmp_path / "out")
    assert sorted(map(str, written)) == sorted(files) == ["a.txt", "sub/b.txt",
                                                          "sub/deep/c.txt"]
    assert files["a.txt"] == "7692c3ad3540bb803c020b3aee66cd8887123234ea0c6e7143c0add73ff431ed"
    data = json.loads((tmp_path / "out" / MANIFEST).read_text())
    assert data["format"] == "mpp-output/1"
    assert leftovers(tmp_path, "out") == []


def test_force_replaces_an_mpp_folder_and_drops_files_no_longer_written(tmp_path):
    """An earlier output's files go, also those the new output does not write."""
    out = tmp_path / "out"
    write_folder(out, filler("old", ("a.txt", "gone/x.txt")))
    write_folder(out, filler("new", ("a.txt",)), force=True)
    assert set(assert_complete(out)) == {"a.txt"}
    assert (out / "a.txt").read_text() == "new" and not (out / "gone").exists()
    assert leftovers(tmp_path, "out") == []


def test_an_existing_mpp_folder_is_kept_without_force(tmp_path):
    """Without force even mpp's own folder is refused."""
    out = tmp_path / "out"
    write_folder(out, filler("old"))
    with pytest.raises(OutputError, match="exists already"):
        write_folder(out, filler("new"))
    assert (out / "a.txt").read_text() == "old"


def test_an_empty_folder_is_used_without_force(tmp_path):
    """An empty folder holds nothing to lose."""
    (tmp_path / "out").mkdir()
    write_folder(tmp_path / "out", filler("one"))
    assert_complete(tmp_path / "out")


@pytest.mark.parametrize("extra", ["notes.txt", "sub/notes.txt", "important/"])
def test_a_foreign_entry_makes_force_refuse_and_change_nothing(tmp_path, extra):
    """A file or folder the manifest does not list: refused, bytes kept."""
    out = tmp_path / "out"
    write_folder(out, filler("old"))
    path = out / extra.rstrip("/")
    if extra.endswith("/"):
        path.mkdir()
        (path / "mine").write_bytes(b"\x00mine")
    else:
        path.write_bytes(b"\x00mine")
    with pytest.raises(OutputError, match=rf"1 entry mpp did not write \({extra}\)"):
        write_folder(out, filler("new"), force=True)
    assert (out / "a.txt").read_text() == "old"
    assert (path / "mine" if extra.endswith("/") else path).read_bytes() == b"\x00mine"
    assert leftovers(tmp_path, "out") == []


def test_a_listed_file_changed_by_hand_is_foreign(tmp_path):
    """A plan edited after mpp wrote it is the user's now: refused, edit kept."""
    out = tmp_path / "out"
    write_folder(out, filler("old"))
    (out / "sub" / "b.txt").write_text("edited")
    with pytest.raises(OutputError, match=r"sub/b.txt \(changed\)"):
        write_folder(out, filler("new"), force=True)
    assert (out / "sub" / "b.txt").read_text() == "edited"


def test_a_listed_file_deleted_by_hand_is_fine(tmp_path):
    """A missing listed file loses nothing: the folder is replaced."""
    out = tmp_path / "out"
    write_folder(out, filler("old"))
    (out / "sub" / "deep" / "c.txt").unlink()
    write_folder(out, filler("new"), force=True)
    assert (out / "sub" / "deep" / "c.txt").read_text() == "new"


def test_links_inside_are_foreign_and_never_followed(tmp_path):
    """A link replacing a listed file, or a listed folder, is foreign; what it points
    to (inside or outside) is untouched."""
    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "b.txt").write_text("old")  # same bytes as the listed file
    out = tmp_path / "out"
    write_folder(out, filler("old"))
    (out / "sub" / "b.txt").unlink()
    (out / "sub" / "b.txt").symlink_to(outside / "b.txt")
    (out / "link").symlink_to("a.txt")
    with pytest.raises(OutputError, match="2 entries"):
        write_folder(out, filler("new"), force=True)
    assert (outside / "b.txt").read_text() == "old" and (out / "link").is_symlink()
    assert foreign_entries(out, read_manifest(out)) == ["link", "sub/b.txt"]


def test_a_listed_folder_replaced_by_a_link_is_foreign(tmp_path):
    """``sub`` turned into a link to a folder outside: never descended, never emptied."""
    outside = tmp_path / "outside"
    filler("old")(outside)  # the same files as sub/ would hold
    out = tmp_path / "out"
    write_folder(out, filler("old"))
    os.rename(out / "sub", tmp_path / "moved")
    (out / "sub").symlink_to(outside)
    with pytest.raises(OutputError, match=r"\(sub\)"):
        write_folder(out, filler("new"), force=True)
    assert sorted(p.name for p in outside.rglob("*")) == ["a.txt", "b.txt", "c.txt", "deep",
                                                          "sub"]


def test_a_manifest_listing_paths_outside_is_not_a_manifest(tmp_path):
    """A manifest naming ``../victim`` (with the right checksum) makes the folder not
    mpp's; the file outside survives."""
    victim = tmp_path / "victim.txt"
    victim.write_text("keep me")
    out = tmp_path / "out"
    out.mkdir()
    (out / MANIFEST).write_text(json.dumps({"format": "mpp-output/1",
                                            "files": {"../victim.txt": sha256(victim)}}))
    assert read_manifest(out) is None
    with pytest.raises(OutputError, match="not an mpp output folder"):
        write_folder(out, filler("new"), force=True)
    assert victim.read_text() == "keep me"


@pytest.mark.parametrize("text", ["", "{", '{"format": "mpp-output/2", "files": {}}',
                                  '{"format": "mpp-output/1", "files": {"a": "x"}}',
                                  '{"format": "mpp-output/1", "files": {"./a": "' + "0" * 64 +
                                  '"}}', '["mpp-output/1"]'])
def test_a_malformed_manifest_is_not_a_manifest(tmp_path, text):
    """Empty, broken, other version, bad checksum or path, wrong shape: not mpp's."""
    (tmp_path / MANIFEST).write_text(text)
    assert read_manifest(tmp_path) is None


def test_an_output_path_that_is_a_link_is_refused(tmp_path):
    """``-o link`` where link points to an mpp folder: refused, the link stays."""
    write_folder(tmp_path / "real", filler("old"))
    (tmp_path / "link").symlink_to("real")
    with pytest.raises(OutputError, match="is a symbolic link"):
        write_folder(tmp_path / "link", filler("new"), force=True)
    assert (tmp_path / "link").is_symlink() and (tmp_path / "real" / "a.txt").read_text() == "old"


@pytest.mark.parametrize("force", [False, True])
def test_a_file_as_the_output_folder_is_refused(tmp_path, force):
    """``-o FILE``: one line, the file kept, nothing left beside it."""
    (tmp_path / "file").write_text("mine")
    with pytest.raises(OutputError, match="is a file, not a folder"):
        write_folder(tmp_path / "file", filler("new"), force=force)
    assert (tmp_path / "file").read_text() == "mine" and leftovers(tmp_path, "file") == []


def test_a_parent_that_is_a_file_is_refused(tmp_path):
    """``-o FILE/out``: one line naming the file."""
    (tmp_path / "file").write_text("mine")
    with pytest.raises(OutputError, match=r"file is not a folder"):
        write_folder(tmp_path / "file" / "deeper" / "out", filler("new"))
    assert leftovers(tmp_path, "file") == []


def test_the_current_folder_is_refused(tmp_path, monkeypatch):
    """``-o .`` (or a folder holding the current one) would pull the floor away."""
    write_folder(tmp_path / "out", filler("old"))
    monkeypatch.chdir(tmp_path / "out" / "sub")
    for path in (".", "..", str(tmp_path / "out")):
        with pytest.raises(OutputError, match="is the current folder or holds it"):
            write_folder(path, filler("new"), force=True)
    assert_complete(tmp_path / "out")


def test_a_failing_write_leaves_no_staging_and_no_new_parents(tmp_path):
    """A full disk half-way: one OutputError line, no staging folder, the parent folders
    this run made are gone again, an earlier output is untouched."""
    def full(folder: Path) -> None:
        filler("new")(folder)
        raise OSError(errno.ENOSPC, "No space left on device")

    with pytest.raises(OutputError, match=r"cannot write \(No space left on device\)"):
        write_folder(tmp_path / "new" / "deeper" / "out", full)
    assert leftovers(tmp_path) == []
    write_folder(tmp_path / "out", filler("old"))
    with pytest.raises(OutputError, match="No space left"):
        write_folder(tmp_path / "out", full, force=True)
    assert (tmp_path / "out" / "a.txt").read_text() == "old"
    assert leftovers(tmp_path, "out") == []


def test_an_interrupt_while_writing_leaves_no_staging(tmp_path):
    """Ctrl-C during the writing: no folder, no staging copy."""
    def interrupted(folder: Path) -> None:
        filler("new")(folder)
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        write_folder(tmp_path / "out", interrupted)
    assert leftovers(tmp_path) == []


def test_atomic_file_failures_are_one_line_and_leave_no_temporary(tmp_path):
    """A folder as the file, a failing write, an existing file without force."""
    (tmp_path / "dir").mkdir()
    with pytest.raises(OutputError, match="is a folder, not a file"), \
            atomic_file(tmp_path / "dir") as tmp:
        tmp.write_text("x")
    with pytest.raises(OutputError, match="No space left"), \
            atomic_file(tmp_path / "new" / "f.json") as tmp:
        raise OSError(errno.ENOSPC, "No space left on device")
    (tmp_path / "f.json").write_text("mine")
    with pytest.raises(OutputError, match="exists already"), \
            atomic_file(tmp_path / "f.json", force=False) as tmp:
        tmp.write_text("x")
    assert leftovers(tmp_path, "dir", "f.json") == [] and not any((tmp_path / "dir").iterdir())
    assert (tmp_path / "f.json").read_text() == "mine"


def test_atomic_file_replaces_a_link_without_following_it(tmp_path):
    """Overwriting a link writes a new file in its place; the link's target is kept."""
    (tmp_path / "target").write_text("mine")
    (tmp_path / "link").symlink_to("target")
    with atomic_file(tmp_path / "link") as tmp:
        tmp.write_text("new")
    assert not (tmp_path / "link").is_symlink() and (tmp_path / "target").read_text() == "mine"


def test_outputs_get_the_usual_permissions(tmp_path):
    """Folders 0o777 and files 0o666 less the umask (temporary files start private)."""
    old = os.umask(0o022)
    try:
        write_folder(tmp_path / "out", filler("one"))
        with atomic_file(tmp_path / "single.json") as tmp:
            tmp.write_text("{}")
    finally:
        os.umask(old)
    mode = {p: stat.S_IMODE(p.stat().st_mode) for p in (tmp_path / "out").rglob("*")}
    mode[tmp_path / "out"] = stat.S_IMODE((tmp_path / "out").stat().st_mode)
    mode[tmp_path / "single.json"] = stat.S_IMODE((tmp_path / "single.json").stat().st_mode)
    assert {m for p, m in mode.items() if p.is_dir()} == {0o755}
    assert {m for p, m in mode.items() if p.is_file()} == {0o644}


# --------------------------------------------------------------------- concurrency

def test_another_run_publishing_first_makes_this_one_fail_cleanly(tmp_path):
    """B finishes while A is still writing: A (no force) fails as if B's folder had been
    there from the start; B's folder stands whole."""
    out = tmp_path / "out"

    def slow_a(folder: Path) -> None:
        filler("a")(folder)
        write_folder(out, filler("b", ("a.txt", "b-only.txt")))

    with pytest.raises(OutputError, match="exists already"):
        write_folder(out, slow_a)
    assert set(assert_complete(out)) == {"a.txt", "b-only.txt"}
    assert {p.read_text() for p in out.rglob("*.txt")} == {"b"}
    assert leftovers(tmp_path, "out") == []


def test_another_run_publishing_first_is_replaced_whole_with_force(tmp_path):
    """Same race with force: A replaces B's complete folder by its own complete one."""
    out = tmp_path / "out"

    def slow_a(folder: Path) -> None:
        filler("a")(folder)
        write_folder(out, filler("b", ("a.txt", "b-only.txt")), force=True)

    write_folder(out, slow_a, force=True)
    assert set(assert_complete(out)) == {"a.txt", "sub/b.txt", "sub/deep/c.txt"}
    assert {p.read_text() for p in out.rglob("*.txt")} == {"a"}
    assert leftovers(tmp_path, "out") == []


def test_a_file_dropped_in_while_writing_makes_force_refuse(tmp_path):
    """A foreign file added during the run is seen at publication: refused, kept."""
    out = tmp_path / "out"
    write_folder(out, filler("old"))

    def meanwhile(folder: Path) -> None:
        filler("new")(folder)
        (out / "notes.txt").write_text("mine")

    with pytest.raises(OutputError, match=r"notes.txt"):
        write_folder(out, meanwhile, force=True)
    assert (out / "notes.txt").read_text() == "mine" and (out / "a.txt").read_text() == "old"
    assert leftovers(tmp_path, "out") == []


def test_a_file_dropped_in_just_before_the_move_is_seen_and_put_back(tmp_path, monkeypatch):
    """A file appears at the last moment before the old folder is moved aside: the moved
    folder is inspected, found foreign and put back whole; nothing is deleted."""
    out = tmp_path / "out"
    write_folder(out, filler("old"))
    real = tempfile.mkdtemp

    def drop_then_mkdtemp(*args, **kwargs):
        if kwargs.get("suffix") == ".old":
            (out / "notes.txt").write_text("mine")
        return real(*args, **kwargs)

    monkeypatch.setattr(tempfile, "mkdtemp", drop_then_mkdtemp)
    with pytest.raises(OutputError, match=r"holds 1 entry mpp did not write \(notes.txt\)"):
        write_folder(out, filler("new"), force=True)
    assert (out / "notes.txt").read_text() == "mine" and (out / "a.txt").read_text() == "old"
    assert leftovers(tmp_path, "out") == []


def test_another_run_taking_the_place_after_the_move_wins_whole(tmp_path, monkeypatch):
    """B publishes between A moving the old folder aside and A putting its own in place:
    A fails cleanly, the old output is removed, B's stands whole."""
    out = tmp_path / "out"
    write_folder(out, filler("old"))
    real = mpp.output.read_manifest

    def read_then_race(folder):
        if str(folder).endswith(".old") and not out.exists():
            write_folder(out, filler("b", ("b-only.txt",)))
        return real(folder)

    monkeypatch.setattr(mpp.output, "read_manifest", read_then_race)
    with pytest.raises(OutputError, match="changed by another process"):
        write_folder(out, filler("a"), force=True)
    monkeypatch.undo()
    assert set(assert_complete(out)) == {"b-only.txt"}
    assert leftovers(tmp_path, "out") == []


def test_another_run_publishing_between_look_and_rename_wins_whole(tmp_path, monkeypatch):
    """The target is absent when A looks, then B's folder appears before A's rename: A's
    rename fails, A says so, B's folder stands whole and A's staging is gone."""
    out = tmp_path / "out"
    real, raced = os.rename, []

    def rename_after_b(src, dst):
        if not raced and str(src).endswith(".staging"):
            raced.append(True)
            write_folder(out, filler("b", ("b-only.txt",)))
        real(src, dst)

    monkeypatch.setattr(os, "rename", rename_after_b)
    with pytest.raises(OutputError, match="changed by another process"):
        write_folder(out, filler("a"))
    monkeypatch.undo()
    assert set(assert_complete(out)) == {"b-only.txt"}
    assert leftovers(tmp_path, "out") == []


def test_a_file_written_into_the_moved_folder_is_never_deleted(tmp_path, monkeypatch):
    """A process holding the old folder open writes into it after its last inspection:
    only the listed files are removed, so that file survives (in the moved-aside folder,
    the one case that leaves it behind)."""
    out = tmp_path / "out"
    write_folder(out, filler("old"))
    real = mpp.output._inspect

    def inspect_then_write(folder, shown, *, force):
        files = real(folder, shown, force=force)
        if str(folder).endswith(".old"):
            (folder / "late.txt").write_text("mine")
        return files

    monkeypatch.setattr(mpp.output, "_inspect", inspect_then_write)
    write_folder(out, filler("new"), force=True)
    assert (out / "a.txt").read_text() == "new"
    [late] = list(tmp_path.glob(".out.*.old/late.txt"))
    assert late.read_text() == "mine" and os.listdir(late.parent) == ["late.txt"]


def _race(out: str, tag: str, barrier, results) -> None:
    """One of two processes writing ``out`` at the same moment."""
    barrier.wait()
    try:
        write_folder(out, filler(tag, tuple(f"f{i:02d}/{tag}-{i}.txt" for i in range(12))),
                     force=True)
        results.put((tag, "ok"))
    except OutputError as exc:
        results.put((tag, str(exc)))


def test_two_processes_writing_one_folder_never_mix(tmp_path):
    """Two processes released together, twenty times: each round ends with one writer's
    complete folder, and a writer that lost says so in one OutputError line."""
    ctx = multiprocessing.get_context("fork")
    out = tmp_path / "out"
    for round_ in range(20):
        barrier, results = ctx.Barrier(2), ctx.Queue()
        procs = [ctx.Process(target=_race, args=(str(out), f"{tag}{round_}", barrier, results))
                 for tag in "ab"]
        for p in procs:
            p.start()
        for p in procs:
            p.join(30)
            assert p.exitcode == 0
        outcome = dict(results.get(timeout=5) for _ in procs)
        assert "ok" in outcome.values()
        lost = [v for v in outcome.values() if v != "ok"]
        assert all("changed by another process" in v for v in lost), lost
        files = assert_complete(out)
        tags = {name.split("/")[1].split("-")[0] for name in files}
        assert len(tags) == 1 and outcome[tags.pop()] == "ok"
        assert leftovers(tmp_path, "out") == []
