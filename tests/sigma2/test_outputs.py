"""sigma2.outputs: the one rule that checks every output of a command and the one set that puts
them in place together, for both packages (docs/reliability.md#outputs)."""
from __future__ import annotations

import os
import signal
import stat
import subprocess
import sys
import threading

import pytest

from sigma2 import outputs
from sigma2.errors import SourceError, UsageError
from sigma2.outputs import OutputSet


def entries(directory) -> list[str]:
    return sorted(os.listdir(directory))


def check(*paths, inputs=(), protected=()):
    """An OutputSet of ``paths`` (made, so checked; nothing written)."""
    return OutputSet({f"--o{i}": p for i, p in enumerate(paths)}, inputs, protected)


# --- regular files: whole or nothing ----------------------------------------------------------

def test_a_regular_file_is_replaced_whole_with_its_permissions(tmp_path):
    path = tmp_path / "out.txt"
    path.write_text("old")
    os.chmod(path, 0o640)
    outputs.write_output(str(path), "new text\n")
    assert path.read_text() == "new text\n" and stat.S_IMODE(os.stat(path).st_mode) == 0o640
    outputs.write_output(str(tmp_path / "b.bin"), b"\x00\xff")
    assert (tmp_path / "b.bin").read_bytes() == b"\x00\xff"
    assert entries(tmp_path) == ["b.bin", "out.txt"]          # no temporary file left


@pytest.mark.parametrize("failing", ["fsync", "replace"])
def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch, failing):
    path = tmp_path / "out.txt"
    path.write_text("old")

    def fail(*args):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(outputs.os, failing, fail)
    with pytest.raises(SourceError, match="out.txt: cannot write: No space left on device"):
        outputs.write_output(str(path), "new" * 100000)
    assert path.read_text() == "old" and entries(tmp_path) == ["out.txt"]


def test_sigint_in_the_middle_of_a_write_leaves_the_old_file_and_no_partial_one(tmp_path,
                                                                                 monkeypatch):
    """A real SIGINT, delivered after the data went to the temporary file and before the rename:
    KeyboardInterrupt propagates, the old file is intact, the temporary file is gone."""
    path = tmp_path / "out.txt"
    path.write_text("old")
    real_fsync = os.fsync

    def interrupted(fd):
        real_fsync(fd)
        os.kill(os.getpid(), signal.SIGINT)   # Python raises KeyboardInterrupt right here
    monkeypatch.setattr(outputs.os, "fsync", interrupted)
    with pytest.raises(KeyboardInterrupt):
        outputs.write_output(str(path), "x" * 1_000_000)
    assert path.read_text() == "old" and entries(tmp_path) == ["out.txt"]


# --- symbolic links and special files ----------------------------------------------------------

def test_a_symlink_stays_a_link_and_its_target_is_written(tmp_path):
    (tmp_path / "real").mkdir()
    target = tmp_path / "real" / "data.txt"
    target.write_text("old")
    (tmp_path / "hop").symlink_to("real/data.txt")            # relative, and a chain of two
    link = tmp_path / "out.txt"
    link.symlink_to(tmp_path / "hop")
    outputs.write_output(str(link), "new")
    assert link.is_symlink() and os.readlink(link) == str(tmp_path / "hop")
    assert (tmp_path / "hop").is_symlink() and target.read_text() == "new"
    assert entries(tmp_path / "real") == ["data.txt"]
    dangling = tmp_path / "later.txt"
    dangling.symlink_to("real/made.txt")                    # a link to a file not yet made
    outputs.write_output(str(dangling), "made")
    assert dangling.is_symlink() and (tmp_path / "real" / "made.txt").read_text() == "made"


def test_the_null_device_is_written_through_and_stays_a_character_device():
    """Writes through devices and links (docs/reliability.md#outputs): `-o /dev/null` run as root
    replaced /dev/null with a regular file."""
    before = set(os.listdir(os.path.dirname(os.devnull)))
    outputs.check_output(os.devnull)
    outputs.write_output(os.devnull, b"x" * 100000)
    assert stat.S_ISCHR(os.stat(os.devnull).st_mode)
    assert set(os.listdir(os.path.dirname(os.devnull))) == before   # no temporary beside it


def test_a_fifo_is_written_through_not_replaced(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(open(fifo, "rb").read()))
    reader.start()
    outputs.write_output(str(fifo), b"through the pipe\n" * 1000)
    reader.join(10)
    assert got == [b"through the pipe\n" * 1000] and stat.S_ISFIFO(os.stat(fifo).st_mode)
    assert entries(tmp_path) == ["pipe"]


@pytest.mark.parametrize("name", ["/dev/stdout", "/dev/fd/1"])
def test_dev_stdout_redirected_to_a_file_is_written_in_place_not_replaced(tmp_path, name):
    """/dev/stdout is a link into /proc: written through the process's own descriptor, in order
    with what the program prints."""
    out = tmp_path / "log.txt"
    code = ("import sys; print('printed first'); from sigma2.outputs import write_output; "
            f"write_output({name!r}, 'then the output\\n'); print('printed last')")
    with open(out, "w") as f:
        inode = os.fstat(f.fileno()).st_ino
        subprocess.run([sys.executable, "-c", code], stdout=f, check=True)
    assert out.read_text() == "printed first\nthen the output\nprinted last\n"
    assert os.stat(out).st_ino == inode and entries(tmp_path) == ["log.txt"]


def test_dash_is_standard_output(capsys):
    outputs.write_output("-", "text\n")
    assert capsys.readouterr().out == "text\n"


# --- checks before a run -------------------------------------------------------------------------

def test_outputs_are_checked_before_anything_is_written(tmp_path):
    src = tmp_path / "in.asm"
    src.write_text(" END\n")
    (tmp_path / "alias.asm").symlink_to(src)
    cases = [(str(tmp_path / "nodir" / "x"), "directory .* does not exist"),
             (str(tmp_path), "it is a directory"),
             (str(src), "one of the input files"),
             (str(tmp_path / "alias.asm"), "one of the input files")]
    for path, message in cases:
        with pytest.raises(SourceError, match=message):
            outputs.check_output(path, inputs=[str(src)])
    a, b = str(tmp_path / "a.lst"), str(tmp_path / "b.lst")
    os.symlink(a, b)
    with pytest.raises(SourceError, match="names the same file for another output"):
        check(a, None, b)
    check("-", os.devnull, os.devnull, a)                   # a stream and devices: fine
    with pytest.raises(UsageError, match="--o0 and --o1 cannot both be - "):
        check("-", "-")
    assert src.read_text() == " END\n"


def test_two_outputs_that_are_one_file_by_its_inode_are_refused(tmp_path):
    """Defect: check_outputs compared resolved paths only, so two hard links of one file (or
    one file through a bind mount or another spelling of a directory) passed as two outputs;
    an existing file is now one by os.stat (st_dev, st_ino)."""
    a, b = tmp_path / "a.lst", tmp_path / "b.lst"
    a.write_text("old\n")
    os.link(a, b)
    (tmp_path / "sub").mkdir()
    (tmp_path / "via").symlink_to(tmp_path / "sub")
    c = tmp_path / "sub" / "c.lst"
    c.write_text("old\n")
    for first, second in ((a, b), (str(c), str(tmp_path / "via" / ".." / "sub" / "c.lst")),
                          (c, tmp_path / "via" / "c.lst")):
        with pytest.raises(SourceError) as info:
            check(str(first), str(second))
        assert str(info.value) == (f"{second}: cannot write: {first} names the same file for "
                                   "another output")
    check(str(a), str(c), str(tmp_path / "new.lst"))                  # three files: fine
    assert a.read_text() == b.read_text() == "old\n"


def test_an_unwritable_directory_is_refused(tmp_path):
    if os.geteuid() == 0:
        pytest.skip("root may write anywhere")
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o500)
    with pytest.raises(SourceError, match="is not writable"):
        outputs.check_output(str(locked / "x"))


# --- the kss747 commands: every output checked before the run, written exactly ----------------

def kss747(*args):
    from click.testing import CliRunner

    from kss747.cli import cli
    return CliRunner().invoke(cli, list(args))


def test_fly_out_writes_exactly_the_named_file(tmp_path):
    """Output paths checked first (docs/reliability.md#outputs): `--out res` printed "saved res" but
    wrote res.npz."""
    import numpy as np
    result = kss747("fly", "--seconds", "0.5", "--out", str(tmp_path / "res"))
    assert result.exit_code == 0 and f"saved {tmp_path / 'res'}" in result.output
    assert entries(tmp_path) == ["res"]
    assert {"t", "MXC", "leg1", "meta"} <= set(np.load(tmp_path / "res").files)


@pytest.mark.parametrize("plot, message", [("nodir/x.png", "nodir/x.png: cannot write: directory"),
                                           ("x.txt", "unknown image format 'txt'"),
                                           ("old.npz", "names the same file for another output")])
def test_fly_refuses_a_bad_output_before_running(tmp_path, plot, message):
    """Output paths checked first (docs/reliability.md#outputs): `--out old.npz --plot nodir/x.png`
    overwrote old.npz and then failed; `--plot x.txt` failed in matplotlib after the run."""
    old = tmp_path / "old.npz"
    old.write_bytes(b"earlier run")
    result = kss747("fly", "--out", str(old), "--plot", str(tmp_path / plot))
    assert result.exit_code == 1 and isinstance(result.exception, SystemExit)
    assert message in result.output and "peak commands" not in result.output    # nothing ran
    assert old.read_bytes() == b"earlier run" and entries(tmp_path) == ["old.npz"]


def test_fly_outputs_to_the_null_device():
    """Both outputs to /dev/null (no suffix: a PNG): written through, still a character device."""
    result = kss747("fly", "--seconds", "0.5", "--out", os.devnull, "--plot", os.devnull)
    assert result.exit_code == 0 and stat.S_ISCHR(os.stat(os.devnull).st_mode)


def test_platform_plot_is_checked_before_the_geometry_is_read(tmp_path):
    geometry = tmp_path / "g.json"
    geometry.write_text("{not json")
    result = kss747("platform", "--geometry", str(geometry), "--plot", str(tmp_path / "x.txt"))
    assert result.exit_code == 1 and "unknown image format 'txt'" in result.output
    result = kss747("platform", "--geometry", str(geometry), "--plot", str(geometry))
    assert result.exit_code == 1 and "one of the input files" in result.output
    assert geometry.read_text() == "{not json"


def test_platform_plot_through_a_symlink_keeps_the_link(tmp_path):
    (tmp_path / "base.png").write_bytes(b"old")
    (tmp_path / "link.png").symlink_to("base.png")
    assert kss747("platform", "--plot", str(tmp_path / "link.png")).exit_code == 0
    assert (tmp_path / "link.png").is_symlink()
    assert (tmp_path / "base.png").read_bytes()[:4] == b"\x89PNG"
    assert entries(tmp_path) == ["base.png", "link.png"]


def test_sigma2_asm_writes_through_the_same_writer(tmp_path):
    """`sigma2 asm -o /dev/null` keeps /dev/null a device; a symlinked listing updates its
    target."""
    from click.testing import CliRunner

    from sigma2.cli import main
    src = tmp_path / "ok.asm"
    src.write_text("         LDA  1\n         END\n")
    (tmp_path / "listing.txt").write_text("old")
    (tmp_path / "link.lst").symlink_to("listing.txt")
    result = CliRunner().invoke(main, ["asm", str(src), "-o", os.devnull,
                                       "--listing", str(tmp_path / "link.lst")])
    assert result.exit_code == 0, result.output
    assert stat.S_ISCHR(os.stat(os.devnull).st_mode) and (tmp_path / "link.lst").is_symlink()
    assert "LDA" in (tmp_path / "listing.txt").read_text()




# --- docs/reliability.md#outputs: the one rule and standard output --------------------------------

def test_a_protected_directory_holds_no_output_by_any_spelling(tmp_path):
    prog = tmp_path / "prog"
    (prog / "sub").mkdir(parents=True)
    (prog / "sub" / "MAIN.asm").write_text("source")
    os.link(prog / "sub" / "MAIN.asm", tmp_path / "hard.png")
    (tmp_path / "via").symlink_to(prog)
    protected = [("the program's sources", str(prog))]
    for path, message in [
            (prog / "sub" / "MAIN.asm", r"it is in the program's sources \(.*prog\)"),
            (prog / "new.png", "it is in the program's sources"),
            (tmp_path / "via" / "sub" / ".." / "new.png", "it is in the program's sources"),
            (tmp_path / "hard.png", "it is a hard link of a file in the program's sources")]:
        with pytest.raises(SourceError, match=message):
            check(str(path), protected=protected)
    with pytest.raises(SourceError, match="it is in the program's sources"):
        check(str(tmp_path / "later"), protected=[("the program's sources",
                                                   str(tmp_path / "later"))])
    check(str(tmp_path / "fine.png"), protected=protected)
    assert (prog / "sub" / "MAIN.asm").read_text() == "source"


def test_an_output_that_is_standard_output_counts_as_dash():
    """/dev/stdout (and /dev/fd/1) is standard output: with `-` besides, two outputs there."""
    for name in ("/dev/stdout", "/dev/fd/1"):
        assert check(name).to_stdout
        with pytest.raises(UsageError, match="--o0 and --o1 cannot both be - "):
            check(name, "-")
    assert not check(os.devnull).to_stdout


@pytest.mark.parametrize("csv", ["/dev/stdout", "x.csv"])
def test_fly_csv_onto_its_own_standard_output_holds_the_csv_alone(tmp_path, csv):
    """Reproducer (docs/reliability.md#outputs): `kss747 fly --csv /dev/stdout > x.csv` put the
    summary at the top of the CSV; so did `--csv x.csv > x.csv` (then the rename lost it). An output
    that resolves to this process's standard output counts as `-`: the summary goes to stderr."""
    with open(tmp_path / "x.csv", "w") as out:
        proc = subprocess.run([sys.executable, "-c", "import sys; from kss747.cli import cli; "
                               "cli(sys.argv[1:])", "fly", "--scenario", "rest", "--seconds",
                               "0.1", "--csv", csv], stdout=out, stderr=subprocess.PIPE,
                              text=True, cwd=tmp_path, timeout=600)   # a hang guard
    assert proc.returncode == 0, proc.stderr
    text = (tmp_path / "x.csv").read_text()
    assert text.startswith("# kss747 fly {") and text.splitlines()[-1].startswith("0.05,")
    assert "peak commands" not in text and "kss747 fly: scenario rest" in proc.stderr
    assert entries(tmp_path) == ["x.csv"]
