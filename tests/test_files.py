"""sigma2.files: the one output writer and the one bounded input reader of both packages
(issue 8 point 5; issue 14 points 2, 3 and 5)."""
from __future__ import annotations

import os
import signal
import stat
import subprocess
import sys
import threading

import pytest

from sigma2 import files
from sigma2.errors import ArgumentError, SourceError


def entries(directory) -> list[str]:
    return sorted(os.listdir(directory))


# --- regular files: whole or nothing ----------------------------------------------------------

def test_a_regular_file_is_replaced_whole_with_its_permissions(tmp_path):
    path = tmp_path / "out.txt"
    path.write_text("old")
    os.chmod(path, 0o640)
    files.write_output(str(path), "new text\n")
    assert path.read_text() == "new text\n" and stat.S_IMODE(os.stat(path).st_mode) == 0o640
    files.write_output(str(tmp_path / "b.bin"), b"\x00\xff")
    assert (tmp_path / "b.bin").read_bytes() == b"\x00\xff"
    assert entries(tmp_path) == ["b.bin", "out.txt"]          # no temporary file left


@pytest.mark.parametrize("failing", ["fsync", "replace"])
def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch, failing):
    path = tmp_path / "out.txt"
    path.write_text("old")

    def fail(*args):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(files.os, failing, fail)
    with pytest.raises(SourceError, match="out.txt: cannot write: No space left on device"):
        files.write_output(str(path), "new" * 100000)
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
    monkeypatch.setattr(files.os, "fsync", interrupted)
    with pytest.raises(KeyboardInterrupt):
        files.write_output(str(path), "x" * 1_000_000)
    assert path.read_text() == "old" and entries(tmp_path) == ["out.txt"]


# --- symbolic links and special files ----------------------------------------------------------

def test_a_symlink_stays_a_link_and_its_target_is_written(tmp_path):
    (tmp_path / "real").mkdir()
    target = tmp_path / "real" / "data.txt"
    target.write_text("old")
    (tmp_path / "hop").symlink_to("real/data.txt")            # relative, and a chain of two
    link = tmp_path / "out.txt"
    link.symlink_to(tmp_path / "hop")
    files.write_output(str(link), "new")
    assert link.is_symlink() and os.readlink(link) == str(tmp_path / "hop")
    assert (tmp_path / "hop").is_symlink() and target.read_text() == "new"
    assert entries(tmp_path / "real") == ["data.txt"]
    dangling = tmp_path / "later.txt"
    dangling.symlink_to("real/made.txt")                    # a link to a file not yet made
    files.write_output(str(dangling), "made")
    assert dangling.is_symlink() and (tmp_path / "real" / "made.txt").read_text() == "made"


def test_the_null_device_is_written_through_and_stays_a_character_device():
    """Issue 14 point 2: `-o /dev/null` run as root replaced /dev/null with a regular file."""
    before = set(os.listdir(os.path.dirname(os.devnull)))
    files.check_output(os.devnull)
    files.write_output(os.devnull, b"x" * 100000)
    assert stat.S_ISCHR(os.stat(os.devnull).st_mode)
    assert set(os.listdir(os.path.dirname(os.devnull))) == before   # no temporary beside it


def test_a_fifo_is_written_through_not_replaced(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(open(fifo, "rb").read()))
    reader.start()
    files.write_output(str(fifo), b"through the pipe\n" * 1000)
    reader.join(10)
    assert got == [b"through the pipe\n" * 1000] and stat.S_ISFIFO(os.stat(fifo).st_mode)
    assert entries(tmp_path) == ["pipe"]


@pytest.mark.parametrize("name", ["/dev/stdout", "/dev/fd/1"])
def test_dev_stdout_redirected_to_a_file_is_written_in_place_not_replaced(tmp_path, name):
    """/dev/stdout is a link into /proc: written through the process's own descriptor, in order
    with what the program prints."""
    out = tmp_path / "log.txt"
    code = ("import sys; print('printed first'); from sigma2.files import write_output; "
            f"write_output({name!r}, 'then the output\\n'); print('printed last')")
    with open(out, "w") as f:
        inode = os.fstat(f.fileno()).st_ino
        subprocess.run([sys.executable, "-c", code], stdout=f, check=True)
    assert out.read_text() == "printed first\nthen the output\nprinted last\n"
    assert os.stat(out).st_ino == inode and entries(tmp_path) == ["log.txt"]


def test_dash_is_standard_output(capsys):
    files.write_output("-", "text\n")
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
            files.check_output(path, inputs=[str(src)])
    a, b = str(tmp_path / "a.lst"), str(tmp_path / "b.lst")
    os.symlink(a, b)
    with pytest.raises(SourceError, match="names the same file for another output"):
        files.check_outputs([a, None, b])
    files.check_outputs(["-", "-", os.devnull, os.devnull, a])   # streams and devices: fine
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
            files.check_outputs([str(first), str(second)])
        assert str(info.value) == (f"{second}: cannot write: {first} names the same file for "
                                   "another output")
    files.check_outputs([str(a), str(c), str(tmp_path / "new.lst")])       # three files: fine
    assert a.read_text() == b.read_text() == "old\n"


def test_an_unwritable_directory_is_refused(tmp_path):
    if os.geteuid() == 0:
        pytest.skip("root may write anywhere")
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o500)
    with pytest.raises(SourceError, match="is not writable"):
        files.check_output(str(locked / "x"))


# --- the kss747 commands: every output checked before the run, written exactly ----------------

def kss747(*args):
    from click.testing import CliRunner

    from kss747.cli import main
    return CliRunner().invoke(main, list(args))


def test_fly_out_writes_exactly_the_named_file(tmp_path):
    """Issue 14 point 3: `--out res` printed "saved res" but wrote res.npz."""
    import numpy as np
    result = kss747("fly", "--seconds", "0.5", "--out", str(tmp_path / "res"))
    assert result.exit_code == 0 and f"saved {tmp_path / 'res'}" in result.output
    assert entries(tmp_path) == ["res"]
    assert {"t", "MXC", "leg1", "meta"} <= set(np.load(tmp_path / "res").files)


@pytest.mark.parametrize("plot, message", [("nodir/x.png", "nodir/x.png: cannot write: directory"),
                                           ("x.txt", "unknown image format 'txt'"),
                                           ("old.npz", "names the same file for another output")])
def test_fly_refuses_a_bad_output_before_running(tmp_path, plot, message):
    """Issue 14 points 3 and 7: `--out old.npz --plot nodir/x.png` overwrote old.npz and then
    failed; `--plot x.txt` failed in matplotlib after the run."""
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


# --- inputs: regular files of a stated size only -----------------------------------------------

def test_read_input_takes_a_regular_file_up_to_its_limit(tmp_path):
    path = tmp_path / "in.txt"
    path.write_bytes(b"x" * 100)
    assert files.read_input(str(path), 100, "source") == b"x" * 100
    with pytest.raises(SourceError, match=r"in.txt: cannot read source: larger than the limit "
                                          r"of 99 bytes"):
        files.read_input(str(path), 99, "source")
    # (a file that cannot be opened was the OSError, for each of six callers to word)
    with pytest.raises(SourceError, match=r"none: cannot read input: No such file or directory"):
        files.read_input(str(tmp_path / "none"), 100)


def test_read_text_locates_the_first_byte_that_is_not_text(tmp_path):
    """Defect: the sweep spec, scenario CSV and geometry readers each decoded on their own and
    named the file only (``not UTF-8 text (byte 9)``); read_text is the one decoder and names the
    line and column (characters from 1) of the first bad byte."""
    path = tmp_path / "t.txt"
    path.write_bytes("a\nbé".encode() + b"\xff\n")          # é: two bytes, one character
    with pytest.raises(SourceError) as info:
        files.read_text(str(path), 100, "spec")
    assert str(info.value) == f"{path}:2:3: cannot read spec: byte X'FF' is not UTF-8 text"
    path.write_bytes(b"\xef\xbb\xbfname\n")
    assert files.read_text(str(path), 100, "spec", "utf-8-sig") == "name\n"
    with pytest.raises(SourceError, match=r"t.txt:1:1: cannot read image: byte X'EF' is not ASCII"):
        files.read_text(str(path), 100, "image", "ascii")
    with pytest.raises(ArgumentError):
        files.read_text(str(path), 100, "spec", "latin-1")


def test_read_input_refuses_devices_fifos_and_directories_at_once(tmp_path):
    """Issue 14 point 5: /dev/zero as an input gave MemoryError; a FIFO with no writer must not
    hang the reader either."""
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    for path, kind in (("/dev/zero", "a character device"), (str(fifo), "a FIFO"),
                       (str(tmp_path), "a directory")):
        with pytest.raises(SourceError) as info:
            files.read_input(path, 1 << 20, "image")
        assert info.value.line == 0 and str(info.value) == (
            f"{path}: cannot read image: it is {kind}, not a regular file")


@pytest.mark.parametrize("command", [["asm", "/dev/zero"], ["asm", "ok.asm", "-x", "/dev/zero"],
                                     ["asm", "xref.asm"], ["link", "/dev/zero", "-o", "x.img"],
                                     ["run", "/dev/zero"], ["dasm", "/dev/zero"]])
def test_every_sigma2_input_is_read_through_the_bounded_reader(tmp_path, monkeypatch, command):
    """Sources, X-REF files (by option and by *#XREF), object files and images."""
    from click.testing import CliRunner

    from sigma2.cli import main
    monkeypatch.chdir(tmp_path)
    (tmp_path / "ok.asm").write_text("         LDA  1\n         END\n")
    (tmp_path / "xref.asm").write_text("*#XREF /dev/zero\n         LDA  1\n         END\n")
    result = CliRunner().invoke(main, command)
    assert result.exit_code == 1 and isinstance(result.exception, SystemExit)
    assert "/dev/zero: cannot read " in result.output and "a character device" in result.output
    assert not (tmp_path / "x.img").exists()


def test_an_oversized_source_is_refused_with_the_limit(tmp_path, monkeypatch):
    from sigma2.asm import assemble_file
    path = tmp_path / "big.asm"
    path.write_text("* comment\n" * 100)
    monkeypatch.setattr("sigma2.asm.xref.SOURCE_LIMIT", 999)
    with pytest.raises(SourceError, match="cannot read source: larger than the limit of 999"):
        assemble_file(str(path))
