"""Interrupted runs leave a valid front; outputs are never half-written or overwritten."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from mpp.cli import main
from mpp.errors import OutputError
from mpp.io import load_front, load_instance, write_json

ROOT = Path(__file__).resolve().parents[1]


def test_sigint_during_ga_writes_an_inexact_front(tmp_path):
    """Ctrl-C in the middle of `mpp front --method ga` still writes a loadable front."""
    out = tmp_path / "front.json"
    cmd = [sys.executable, "-m", "mpp.cli", "front", str(ROOT / "instances/5.json"),
           "--method", "ga", "--preset", "paper", "--generations", "300", "--seed", "3",
           "-o", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    for line in proc.stderr:  # wait until the GA has finished a generation
        if "generation 2" in line or time.monotonic() > deadline:
            break
    proc.send_signal(signal.SIGINT)
    proc.communicate(timeout=120)
    assert proc.returncode == 0
    front = load_front(out, load_instance(ROOT / "instances/5.json"))
    assert front.exact is False and len(front) > 0
    assert front.stats["interrupted"] is True


def test_one_worker_gives_byte_identical_exact_fronts(tmp_path):
    """Two one-worker exact-front runs with the same arguments write identical files
    (CP-SAT's single-thread search is deterministic)."""
    texts = []
    for name in ("a.json", "b.json"):
        assert main(["front", str(ROOT / "instances/4c.json"), "--workers", "1",
                     "-o", str(tmp_path / name)]) == 0
        texts.append((tmp_path / name).read_text())
    assert texts[0] == texts[1]


def test_the_portfolio_gives_the_same_points_within_the_resolution(tmp_path):
    """With the default 8-worker portfolio, whose threads' timing decides where a proof
    stops within the model's resolution (and so which of the tied plans is kept), two
    runs give the same points up to what the README's merge rule allows: 1e-4 relative
    plus the resolution (twice: a CP value overestimates by up to one, a proof stops
    within one)."""
    fronts = []
    for name in ("a.json", "b.json"):
        assert main(["front", str(ROOT / "instances/4c.json"), "-o", str(tmp_path / name)]) == 0
        fronts.append(json.loads((tmp_path / name).read_text()))
    first, second = fronts
    assert len(first["points"]) == len(second["points"]) > 1
    resolution = [first["stats"]["resolution"][n] for n in first["objectives"]]
    for p, q in zip(first["points"], second["points"], strict=True):
        assert all(abs(a - b) <= 1e-4 * abs(a) + 2 * r
                   for a, b, r in zip(p, q, resolution, strict=True))


def test_existing_output_is_kept_without_force(tmp_path, capsys):
    """An existing output file is not overwritten unless --force is given (exit 2)."""
    out = tmp_path / "front.json"
    out.write_text("keep me")
    assert main(["front", str(ROOT / "instances/1.json"), "-o", str(out)]) == 2
    assert out.read_text() == "keep me"
    assert "--force" in capsys.readouterr().err
    assert main(["front", str(ROOT / "instances/1.json"), "-o", str(out), "--force"]) == 0
    assert json.loads(out.read_text())["format"] == "mpp-front/1"


def test_failed_write_leaves_no_file(tmp_path):
    """A write that fails half-way leaves neither the target nor a temporary file."""
    target = tmp_path / "out.json"
    with pytest.raises(TypeError):
        write_json(target, {"fine": 1, "bad": object()})
    assert os.listdir(tmp_path) == []


def test_failed_rename_leaves_no_temporary_file(tmp_path, monkeypatch):
    """If the final rename fails (say, the disk is full), the temporary file is removed
    and the failure is one `OutputError` line."""
    target = tmp_path / "out.json"

    def refuse(src, dst):
        raise OSError("no space left on device")

    monkeypatch.setattr(os, "replace", refuse)
    with pytest.raises(OutputError, match="out.json: cannot write"):
        write_json(target, {"fine": 1})
    assert os.listdir(tmp_path) == []


BROKEN = sorted((ROOT / "tests" / "data" / "broken").glob("*.json"))


@pytest.mark.parametrize("path", BROKEN, ids=[p.stem for p in BROKEN])
def test_cli_rejects_every_broken_file_in_one_line(path, capsys):
    """Each broken instance gets exit code 2 and one line on stderr, never a traceback."""
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("mpp: error: ")
    assert "Traceback" not in err


def test_a_100_mb_file_is_rejected_cleanly(tmp_path, capsys):
    """A 100 MB file that is not an instance is one clear error, not a crash."""
    path = tmp_path / "huge.json"
    with path.open("w") as out:
        out.write('{"name": "huge", "uavs": [], "tasks": [], "gcss": [], "padding": "')
        chunk = "x" * (1 << 20)
        for _ in range(100):
            out.write(chunk)
        out.write('"}')
    assert main(["validate", str(path)]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_cyclic_dependencies_are_infeasible_with_an_explanation(tmp_path, capsys):
    """before(a, b) and before(b, a) load, and optimize explains why no plan exists."""
    data = json.loads((ROOT / "instances/4d.json").read_text())
    a, b = data["tasks"][0]["id"], data["tasks"][1]["id"]
    data["dependencies"] = [{"type": "before", "a": a, "b": b},
                            {"type": "before", "a": b, "b": a}]
    path = tmp_path / "cyclic.json"
    path.write_text(json.dumps(data))
    assert main(["validate", str(path)]) == 0
    assert main(["optimize", str(path), "--objective", "makespan_h"]) == 1
    out = capsys.readouterr().out
    assert f"before({a}, {b})" in out and f"before({b}, {a})" in out
