"""`mpp solve`: the main job writes a complete output folder, or nothing, and loses nothing."""

import errno
import importlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
from foundation_support import tiny_dict
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

import mpp.mobb
import mpp.plotting
import mpp.report
from mpp.cli import main
from mpp.errors import NoPlanError
from mpp.io import load_front, load_instance
from mpp.output import MANIFEST, atomic_file, foreign_entries, read_manifest
from mpp.solve import merge, solve, write_solution

ROOT = Path(__file__).resolve().parents[1]


def test_solve_writes_front_plans_pictures_and_exports(tmp_path, capsys):
    """The output folder holds the front, one plan per point, pictures and exports."""
    out = tmp_path / "one"
    assert main(["solve", str(ROOT / "instances/1.json"), "-o", str(out)]) == 0
    instance = load_instance(ROOT / "instances/1.json")
    front = load_front(out / "front.json", instance)
    assert front.exact and len(front) >= 1
    n = len(front)
    assert len(list((out / "plans").glob("*.json"))) == n
    assert len(list((out / "pictures").glob("plan-*.png"))) == n
    assert (out / "pictures" / "front.png").stat().st_size > 0
    assert len(list((out / "exports").glob("*.geojson"))) == n
    flying = sum(1 for plan in front.plans for up in plan.uavs.values() if up.sequence)
    assert len(list((out / "exports").glob("*.plan"))) == flying
    assert "point(s)" in capsys.readouterr().out


def test_existing_folder_is_kept_without_force(tmp_path):
    """An existing output folder is not replaced without --force."""
    out = tmp_path / "keep"
    out.mkdir()
    (out / "mine.txt").write_text("mine")
    assert main(["solve", str(ROOT / "instances/1.json"), "-o", str(out)]) == 2
    assert (out / "mine.txt").read_text() == "mine"


def test_auto_falls_back_to_the_heuristic_when_the_exact_front_is_not_proven():
    """When the exact front stops unproven (here after one sub-solve, a budget that does
    not depend on the machine's speed, unlike a time limit too short to prove 4d), auto
    returns the heuristic-completed, inexact front, which keeps the exact point or
    beats it."""
    instance = load_instance(ROOT / "instances/1.json")
    exact = mpp.mobb.exact_front(instance, ("distance_nm", "makespan_h"), max_subsolves=1)
    assert not exact.exact and len(exact) == 1
    # 5 s for one sub-solve of 0.2 s, with room for a loaded machine
    front = solve(instance, method="auto", time_limit=10.0, seed=1, max_subsolves=1)
    assert not front.exact and front.method == "exact+lns"
    assert front.stats["exact_points"] == 1 and front.stats["exact_subsolves"] == 1
    assert "exact" in front.provenance() or any(
        mpp.front.dominates(p, exact.points[0]) for p in front.points)
    assert any(all(p <= e + 1e-9 * max(1.0, e) for p, e in zip(point, exact.points[0],
                                                                strict=True))
               for point in front.points)


def test_the_completion_aims_cp_sat_neighbourhoods_at_the_lower_bound_set(monkeypatch):
    """After the hybrid, an unproven exact front's completion hands its merged points and
    its lower bound set to `close_gap`; each plan that finds and nothing else had is in
    the front with provenance ``neighbourhood``, or dominated by a point of it."""
    import mpp.cp.neighbourhoods

    calls = []

    def spy(solver, objectives, front, corners, deadline, seed=0, workers=None):
        found = close_gap(solver, objectives, front, corners, deadline, seed, workers)
        calls.append((list(corners), {p for p, _ in front}, found))
        return found

    close_gap = mpp.cp.neighbourhoods.close_gap
    monkeypatch.setattr(mpp.cp.neighbourhoods, "close_gap", spy)
    instance = load_instance(ROOT / "instances/1.json")
    front = solve(instance, method="exact", time_limit=10.0, seed=1, max_subsolves=1)
    ((corners, before, found),) = calls
    assert corners == front.stats["lower_bounds"]
    provenance = dict(zip(front.points, front.provenance(), strict=True))
    for result in found:
        point = tuple(result.objectives[n] for n in front.objectives)
        if point in before:
            continue
        assert provenance.get(point) == "neighbourhood" or any(
            mpp.front.dominates(p, point) for p in front.points)


def test_a_mission_without_a_plan_is_no_success(tmp_path, capsys):
    """Cyclic ``before`` relations load, but no plan exists: the heuristic finds none
    and says so (`NoPlanError`; on the CLI one line, exit 1, no output folder), never
    an empty front reported as success."""
    data = tiny_dict()
    for task in data["tasks"]:
        del task["window"]
        task["duration_h"] = 0.5
    data["dependencies"] = [{"type": "before", "a": "t1", "b": "t2"},
                            {"type": "before", "a": "t2", "b": "t1"}]
    path = tmp_path / "cyclic.json"
    path.write_text(json.dumps(data))
    with pytest.raises(NoPlanError):
        solve(load_instance(path), method="hybrid", time_limit=0.5)
    out = tmp_path / "none"
    assert main(["solve", str(path), "--method", "hybrid", "--time-limit", "0.5",
                 "-o", str(out)]) == 1
    assert "no plan" in capsys.readouterr().out and not out.exists()


def test_a_failure_while_writing_leaves_no_folder(tmp_path, monkeypatch):
    """If a picture fails half-way, neither the folder nor its staging copy remains."""
    instance = load_instance(ROOT / "instances/1.json")
    front = solve(instance, method="exact")

    def broken(*args, **kwargs):
        raise RuntimeError("disk full")

    monkeypatch.setattr(mpp.plotting, "plot_plan", broken)
    with pytest.raises(RuntimeError):
        write_solution(instance, front, tmp_path / "out")
    assert list(tmp_path.iterdir()) == []


# ------------------------------------------------------------ the output folder is safe

SOLVE3 = ["solve", str(ROOT / "instances/3.json"), "--objectives", "cost,uavs"]


@pytest.fixture(scope="module")
def stored():
    """Instance 3 and its stored cost/uavs front (one plan): `mpp solve` without solving."""
    instance = load_instance(ROOT / "instances/3.json")
    return instance, load_front(ROOT / "instances/fronts/3__cost__uavs.json", instance)


@pytest.fixture
def no_solving(monkeypatch, stored):
    """`mpp solve` returns the stored front at once; the writing is the real one."""
    module = importlib.import_module("mpp.solve")  # `mpp.solve` is the function
    monkeypatch.setattr(module, "solve", lambda *args, **kwargs: stored[1])


def light_outputs(patch: pytest.MonkeyPatch) -> None:
    """Pictures and the report as a few bytes, still written through `atomic_file`: the
    folder logic is under test, not matplotlib and bokeh (which cost about a second a
    folder)."""
    def light(*args, **kwargs) -> None:
        with atomic_file(args[-1]) as tmp:
            tmp.write_bytes(b"light")

    patch.setattr(mpp.plotting, "plot_plan", light)
    patch.setattr(mpp.plotting, "plot_front", lambda *args, **kwargs: None)
    patch.setattr(mpp.plotting, "save_figure", light)
    patch.setattr(mpp.report, "write_report", light)


@pytest.fixture(scope="module")
def pristine(tmp_path_factory, stored):
    """The folder `mpp solve` writes for the stored front (light pictures), and its
    snapshot."""
    out = tmp_path_factory.mktemp("pristine") / "out"
    with pytest.MonkeyPatch.context() as patch:
        light_outputs(patch)
        write_solution(*stored, out)
    return out, snapshot(out)


def snapshot(root: Path) -> dict[str, tuple] | None:
    """Every entry under ``root``, links not followed: ("dir",), ("file", bytes) or
    ("link", target); None when ``root`` does not exist."""
    if not os.path.lexists(root):
        return None
    tree: dict[str, tuple] = {}

    def walk(folder: Path, prefix: str) -> None:
        for entry in os.scandir(folder):
            rel = prefix + entry.name
            if entry.is_symlink():
                tree[rel] = ("link", os.readlink(entry.path))
            elif entry.is_dir():
                tree[rel] = ("dir",)
                walk(Path(entry.path), rel + "/")
            else:
                tree[rel] = ("file", Path(entry.path).read_bytes())

    walk(root, "")
    return tree


def replaceable(tree: dict[str, tuple] | None, pristine: dict[str, tuple]) -> bool:
    """The rule, from the test's side: absent or empty, or the pristine output with its
    manifest intact and nothing added or changed (listed files may be missing)."""
    if not tree:
        return True
    if tree.get(MANIFEST) != pristine[MANIFEST]:
        return False
    return all(pristine.get(rel) == kind for rel, kind in tree.items())


def one_line_error(err: str) -> str:
    """The one 'mpp: error:' line ending stderr (progress lines may come before it)."""
    assert "Traceback" not in err
    last = err.strip().splitlines()[-1]
    assert last.startswith("mpp: error: ")
    return last


NAMES = ("front.json", "plans", "01.json", "pictures", "notes.txt", "important", MANIFEST)
LINKS = ("../outside/secret.txt", "../outside", "front.json", "plans", "missing", "ABSOLUTE")
OPERATION = st.one_of(
    st.tuples(st.just("file"), st.lists(st.sampled_from(NAMES), min_size=1, max_size=3),
              st.binary(max_size=6)),
    st.tuples(st.just("dir"), st.lists(st.sampled_from(NAMES), min_size=1, max_size=3),
              st.none()),
    st.tuples(st.just("link"), st.lists(st.sampled_from(NAMES), min_size=1, max_size=3),
              st.sampled_from(LINKS)),
    st.tuples(st.sampled_from(("change", "delete")), st.integers(0, 99), st.none()),
)
DELETE = st.tuples(st.just("delete"), st.integers(0, 99), st.none())  # often replaceable


def build_tree(out: Path, outside: Path, base: str, operations, pristine_dir: Path) -> None:
    """Start from nothing, an empty folder or a real output, then add files, folders and
    links (to inside and outside), change or delete the output's files."""
    if base == "empty":
        out.mkdir()
    elif base == "output":
        shutil.copytree(pristine_dir, out, symlinks=True)
    listed = sorted(p for p in out.rglob("*") if p.is_file()) if out.exists() else []
    for kind, where, what in operations:
        if kind in ("change", "delete"):
            if listed and listed[where % len(listed)].is_file():
                path = listed[where % len(listed)]
                if kind == "delete":
                    path.unlink()
                else:
                    path.write_bytes(path.read_bytes() + b"!")
            continue
        path = out.joinpath(*where)
        if os.path.lexists(path):
            continue
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
        except OSError:  # a file or a link on the way
            continue
        if kind == "file":
            path.write_bytes(what)
        elif kind == "dir":
            path.mkdir()
        else:
            path.symlink_to(str(outside) if what == "ABSOLUTE" else what)


@settings(max_examples=100, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(base=st.sampled_from(("absent", "empty", "output")),
       operations=st.lists(OPERATION, max_size=4) | st.lists(DELETE, max_size=3))
def test_force_never_loses_what_mpp_did_not_write(no_solving, pristine, capsys, monkeypatch,
                                                  base, operations):
    """Random trees in the output folder (files, folders, links pointing inside and
    outside, the output's own files changed or deleted), then `mpp solve --force`: either
    it refuses with exit 2, one line and nothing changed, or the folder was replaceable
    and now holds exactly the new output; outside is never touched, nothing is left
    beside the folder."""
    light_outputs(monkeypatch)
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        outside, out = root / "outside", root / "out"
        (outside / "sub").mkdir(parents=True)
        (outside / "secret.txt").write_bytes(b"secret")
        (outside / "sub" / "y.txt").write_bytes(b"y")
        build_tree(out, outside, base, operations, pristine[0])
        before, outside_before = snapshot(out), snapshot(outside)
        capsys.readouterr()
        rc = main([*SOLVE3, "-o", str(out), "--force"])
        err = capsys.readouterr().err
        assert snapshot(outside) == outside_before
        if replaceable(before, pristine[1]):
            event("replaced")
            assert rc == 0, err
            assert snapshot(out) == pristine[1]
        else:
            event("refused")
            assert rc == 2
            one_line_error(err)
            assert snapshot(out) == before
        assert sorted(os.listdir(root)) == sorted({"outside", *(["out"] if out.exists()
                                                              else [])})


def test_the_issue_example_a_subfolder_of_my_own_is_kept(no_solving, tmp_path, capsys):
    """`important/` in a folder: refused (exit 2), one line saying what to do."""
    out = tmp_path / "missions"
    (out / "important").mkdir(parents=True)
    (out / "important" / "plan.txt").write_text("mine")
    assert main([*SOLVE3, "-o", str(out), "--force"]) == 2
    assert "not an mpp output folder" in one_line_error(capsys.readouterr().err)
    assert (out / "important" / "plan.txt").read_text() == "mine"


def test_force_replaces_an_earlier_output(no_solving, tmp_path, pristine, monkeypatch):
    """The planner's loop: solve, solve again with --force."""
    light_outputs(monkeypatch)
    out = tmp_path / "out"
    assert main([*SOLVE3, "-o", str(out)]) == 0
    (out / "plans" / "01.json").unlink()
    assert main([*SOLVE3, "-o", str(out), "--force"]) == 0
    assert snapshot(out) == pristine[1] and os.listdir(tmp_path) == ["out"]


@pytest.mark.parametrize("force", [[], ["--force"]])
def test_a_file_as_the_output_is_one_line(tmp_path, capsys, force):
    """`-o FILE`: exit 2 before any solving, the file kept, nothing beside it."""
    (tmp_path / "file").write_text("mine")
    assert main([*SOLVE3, "-o", str(tmp_path / "file"), *force]) == 2
    assert "is a file, not a folder" in one_line_error(capsys.readouterr().err)
    assert (tmp_path / "file").read_text() == "mine" and os.listdir(tmp_path) == ["file"]


def test_a_parent_that_is_a_file_is_one_line(tmp_path, capsys):
    """`-o FILE/out`: exit 2, one line naming the file."""
    (tmp_path / "file").write_text("mine")
    assert main([*SOLVE3, "-o", str(tmp_path / "file" / "out")]) == 2
    assert "file is not a folder" in one_line_error(capsys.readouterr().err)


def test_a_full_disk_is_one_line_and_leaves_nothing(no_solving, tmp_path, capsys,
                                                    monkeypatch):
    """The first picture fails with ENOSPC: exit 2, one line, no staging folder, and the
    parent folders the run made are gone again."""
    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(mpp.plotting, "plot_plan", full)
    assert main([*SOLVE3, "-o", str(tmp_path / "new" / "out")]) == 2
    assert "cannot write (No space left on device)" in one_line_error(capsys.readouterr().err)
    assert os.listdir(tmp_path) == []


def run_mpp(*args: str, unprivileged: bool = False,
            preexec=None) -> subprocess.CompletedProcess:
    """`python -m mpp ARGS` from the worktree; ``unprivileged`` drops root's power to
    write anywhere (setpriv), so that permissions apply."""
    command = [sys.executable, "-m", "mpp", *args]
    if unprivileged and os.geteuid() == 0:
        setpriv = shutil.which("setpriv")
        if setpriv is None:
            pytest.skip("running as root without setpriv: permissions cannot deny a write")
        command = [setpriv, "--bounding-set=-dac_override,-dac_read_search", *command]
    return subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=120,
                          preexec_fn=preexec, env={**os.environ, "PYTHONDONTWRITEBYTECODE": "1"})


def test_an_unwritable_folder_is_one_line(tmp_path):
    """A parent without write permission, and an earlier output whose plans/ folder is
    read-only: exit 2, one line, nothing changed or left behind."""
    ro = tmp_path / "ro"
    ro.mkdir(mode=0o555)
    out = tmp_path / "out"
    (out / "plans").mkdir(parents=True)
    try:
        done = run_mpp(*SOLVE3, "-o", str(ro / "out"), unprivileged=True)
        assert done.returncode == 2 and "ro: folder not writable" in one_line_error(done.stderr)
        assert os.listdir(ro) == []
        os.rmdir(out / "plans")
        assert run_mpp(*SOLVE3, "-o", str(out), "--method", "exact").returncode == 0
        before = snapshot(out)
        (out / "plans").chmod(0o555)
        done = run_mpp(*SOLVE3, "-o", str(out), "--force", unprivileged=True)
        assert done.returncode == 2
        assert "plans: folder not writable" in one_line_error(done.stderr)
        assert snapshot(out) == before and sorted(os.listdir(tmp_path)) == ["out", "ro"]
    finally:
        ro.chmod(0o755)
        if (out / "plans").exists():
            (out / "plans").chmod(0o755)


def test_a_write_failing_in_the_os_is_one_line_and_leaves_nothing(tmp_path):
    """A real failing write: the file size limit (RLIMIT_FSIZE, SIGXFSZ ignored) lets the
    small JSON files through and stops the first picture with EFBIG, as a full disk would
    with ENOSPC. Exit 2, one line, no staging folder, no temporary file."""
    import resource
    import signal

    def small_files_only() -> None:
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (16_384, 16_384))

    done = run_mpp(*SOLVE3, "-o", str(tmp_path / "out"), "--method", "exact",
                   preexec=small_files_only)
    assert done.returncode == 2, done.stderr
    assert "cannot write (File too large)" in one_line_error(done.stderr)
    assert os.listdir(tmp_path) == []


def test_two_solves_into_one_folder_at_once_never_mix(tmp_path):
    """Two `mpp solve --force` processes with different objectives into one folder: the
    folder holds one run's complete output (its manifest verifies every file, nothing
    else is there); a run that lost exits 2 with one line."""
    out = tmp_path / "out"
    runs = [subprocess.Popen([sys.executable, "-m", "mpp", "solve", str(ROOT / "instances/3.json"),
                              "-o", str(out), "--force", "--method", "exact",
                              "--objectives", objectives], cwd=ROOT, text=True,
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
            for objectives in ("cost,uavs", "distance_nm,makespan_h")]
    outcomes = [(run.wait(timeout=120), run.stderr.read()) for run in runs]
    assert any(rc == 0 for rc, _ in outcomes), outcomes
    for rc, err in outcomes:
        assert rc in (0, 2), err
        if rc == 2:
            one_line_error(err)
    files = read_manifest(out)
    assert files is not None and foreign_entries(out, files) == []
    assert {str(p.relative_to(out)) for p in out.rglob("*") if p.is_file()} == {*files, MANIFEST}
    assert os.listdir(tmp_path) == ["out"]


@pytest.mark.parametrize("name", ["ladder/t6_s1", "4d"])
def test_a_merged_anytime_front_is_not_dominated_by_the_ga_front(name):
    """An exact front cut short (two sub-solves) and completed by the hybrid is never
    beaten by the GA's front (fast preset, 12,000 evaluations at most): no GA point is
    missing from it, or better than all its points; its provenance is per point and
    its certified gap bounds the GA's points too. On both missions the first sub-solve
    proves the least distance within the budget, so this holds on a loaded machine too:
    that point cannot be dominated."""
    instance = load_instance(ROOT / f"instances/{name}.json")
    objectives = ("distance_nm", "makespan_h")
    merged = solve(instance, objectives, method="exact", time_limit=10.0, seed=2,
                   max_subsolves=2)
    assert not merged.exact and len(merged.provenance()) == len(merged)
    for point, plan in zip(merged.points, merged.plans, strict=True):  # MODEL.md's judge
        verdict = mpp.evaluate(instance, plan)
        assert verdict.feasible and point == tuple(verdict.objectives[n] for n in objectives)
    ga = mpp.ga.nsga2(instance, objectives, seed=2, params=mpp.ga.GAParams.fast()).front
    assert not all(any(mpp.front.dominates(g, p) for g in ga.points) for p in merged.points)
    gap = merged.stats["gap"]
    if gap is not None:
        for g in ga.points:
            assert any(all(x <= y * (1 + gap) + 1e-9 for x, y in zip(p, g, strict=True))
                       for p in merged.points)


def test_a_merge_that_closes_the_certificate_is_exact():
    """`merge` marks its front exact when its points close the exact run's lower bound
    set (`closed_points`): a cut-short front completed by the proven front's points,
    with the proven front's certificate, is exact and that front; with the cut front's
    own certificate it stays open."""
    from dataclasses import replace

    from mpp.model import FrozenMap

    instance = load_instance(ROOT / "instances/1.json")
    objectives = ("distance_nm", "makespan_h")
    full = mpp.mobb.exact_front(instance, objectives)
    cut = mpp.mobb.exact_front(instance, objectives, max_subsolves=1)
    assert full.exact and not cut.exact
    assert not merge(cut, full).exact
    certified = replace(cut, stats=FrozenMap({**cut.stats,
                                              "lower_bounds": full.stats["lower_bounds"]}))
    merged = merge(certified, full)
    assert merged.exact and merged.points == full.points
