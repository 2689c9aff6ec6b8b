"""scripts/keep-runs.sh on a constructed study directory: every finished run (completed or failed)
is kept as its summary.json and the case's adhesion line, a run in flight is not; with a
results.csv only the runs it names are kept; a results.csv without a key column is refused
with exit 2."""

import os
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "scripts", "keep-runs.sh")


def make_run(out, key, status):
    d = out / "runs" / key
    d.mkdir(parents=True)
    (d / "case.yaml").write_text(
        "scenario:\n  type: hourglass\n  material:\n"
        f"    adhesion: {{model: constant, fraction: {len(key)}}}\n  seed: 1\n")
    if status:
        (d / "summary.json").write_text(f'{{\n  "status": "{status}",\n  "steps": 10\n}}\n')


def keep(out, dest, *extra):
    return subprocess.run(["bash", SCRIPT, str(out), str(dest), *extra],
                          capture_output=True, text=True)


def test_keeps_every_finished_run(tmp_path):
    out, dest = tmp_path / "out", tmp_path / "dest"
    make_run(out, "aaaa", "completed")
    make_run(out, "bbbbbb", "failed")
    make_run(out, "cc", "running")  # in flight: a summary without a final status
    make_run(out, "dd", None)        # not started
    r = keep(out, dest)
    assert r.returncode == 0, r.stderr
    assert "2 finished runs" in r.stdout
    assert sorted(os.listdir(dest / "runs")) == ["aaaa", "bbbbbb"]
    assert (dest / "runs" / "aaaa" / "summary.json").read_text() == \
        (out / "runs" / "aaaa" / "summary.json").read_text()
    assert (dest / "runs" / "bbbbbb" / "case.yaml").read_text().strip() == \
        "adhesion: {model: constant, fraction: 6}"


def test_a_results_csv_keeps_only_its_runs(tmp_path):
    out, dest = tmp_path / "out", tmp_path / "dest"
    for k in ("k1", "k2", "k3"):
        make_run(out, k, "completed")
    csv = tmp_path / "results.csv"
    csv.write_text('phase,G,seed,key,status,message\n'
                   'sweep,1,0,k1,completed,""\n'
                   'law,0.063,1,k3,completed,"a, b"\n'
                   'law,0.063,2,k3,completed,""\n')
    r = keep(out, dest, str(csv))
    assert r.returncode == 0, r.stderr
    assert sorted(os.listdir(dest / "runs")) == ["k1", "k3"]


def test_a_results_csv_without_keys_is_refused(tmp_path):
    out, dest = tmp_path / "out", tmp_path / "dest"
    make_run(out, "k1", "completed")
    csv = tmp_path / "results.csv"
    csv.write_text("phase,G\nsweep,1\n")
    r = keep(out, dest, str(csv))
    assert r.returncode == 2
    assert "no key column" in r.stderr
    assert not (dest / "runs").exists()
