"""The command line under faults: every failure is one line naming the path and the cause
(no traceback), nothing is created before the input is checked, and a run that failed
stays resumable."""

import errno

import pytest
from fault_kit import CLI_ARGS, FileFaults, assert_same_run, snapshot

import keepout.lock
from keepout.cli import main
from keepout.lock import FolderLock


def cli(capsys, *args):
    code = main(list(args))
    captured = capsys.readouterr()
    return code, captured.err.strip()


def one_line(err):
    return err and "\n" not in err and "Traceback" not in err


def test_out_that_is_a_file_or_lies_below_one(tmp_path, capsys):
    (tmp_path / "file").write_text("x")
    code, err = cli(capsys, *CLI_ARGS, "--out", str(tmp_path / "file"))
    assert code == 2 and one_line(err) and f"{tmp_path / 'file'} is a file, not a folder" in err
    code, err = cli(capsys, *CLI_ARGS, "--out", str(tmp_path / "file" / "run"))
    assert code == 1 and one_line(err) and "Not a directory" in err
    assert str(tmp_path / "file") in err
    assert (tmp_path / "file").read_text() == "x"


def test_a_missing_config_file(tmp_path, capsys):
    code, err = cli(capsys, "experiment", "improvement", "--config",
                    str(tmp_path / "missing.toml"), "--out", str(tmp_path / "out"))
    assert code == 1 and one_line(err)
    assert f"{tmp_path / 'missing.toml'}: No such file or directory" in err
    assert not (tmp_path / "out").exists()


def test_a_full_disk_mid_run_is_one_line_and_the_run_resumes(tmp_path, capsys, monkeypatch,
                                                             reference):
    out = tmp_path / "run"
    with monkeypatch.context() as patch:
        FileFaults("write", 5).install(patch)  # the attacker's checkpoint at trial 4
        code, err = cli(capsys, *CLI_ARGS, "--out", str(out))
    assert code == 1 and one_line(err)
    assert err.endswith(f"{out / 'checkpoint' / 'attacker-0000004.npz'}: No space left on device")
    assert cli(capsys, *CLI_ARGS, "--out", str(out), "--resume")[0] == 0
    assert_same_run(out, reference)


def test_a_read_only_folder_is_one_line(tmp_path, capsys, monkeypatch):
    """The lock file cannot be created (EACCES, as in a read-only folder; simulated: the
    tests may run as root, whom permissions do not stop)."""
    import os

    class ReadOnly:
        def __getattr__(self, name):
            if name == "open":
                def refuse(path, *args):
                    raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), str(path))
                return refuse
            return getattr(os, name)

    monkeypatch.setattr(keepout.lock, "os", ReadOnly())
    code, err = cli(capsys, *CLI_ARGS, "--out", str(tmp_path / "run"))
    assert code == 1 and one_line(err)
    assert err.endswith(f"{tmp_path / 'run' / '.lock'}: Permission denied")


def test_a_bad_seed_creates_nothing(tmp_path, capsys):
    with pytest.raises(SystemExit):
        main([*CLI_ARGS, "--out", str(tmp_path / "run"), "--seed", "-1"])
    assert "argument --seed: must be a non-negative" in capsys.readouterr().err
    assert not (tmp_path / "run").exists()


def test_resume_with_fewer_trials_than_done_fails_and_keeps_the_config(killed, capsys):
    before = snapshot(killed)
    code, err = cli(capsys, *CLI_ARGS, "--out", str(killed), "--resume", "--trials", "1")
    assert code == 2 and one_line(err) and "2 trials are done, more than the 1 asked for" in err
    assert snapshot(killed) == before


def test_a_locked_run_and_a_locked_sweep_are_refused(killed, tmp_path, capsys):
    with FolderLock(killed):
        code, err = cli(capsys, *CLI_ARGS, "--out", str(killed), "--resume")
        assert code == 2 and one_line(err) and "in use by another keepout process" in err
    with FolderLock(tmp_path / "sweep"):
        code, err = cli(capsys, "experiment", "improvement", "--game", "goofspiel",
                        "--preset", "smoke", "--out", str(tmp_path / "sweep"), "--quiet")
        assert code == 2 and one_line(err) and "in use by another keepout process" in err
    assert list((tmp_path / "sweep").iterdir()) == [tmp_path / "sweep" / ".lock"]
