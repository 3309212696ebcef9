"""docs/reliability.md#interrupts: one Ctrl-C stops every kss747 command (fly, also while JSBSim
generates a flight; compare; timing; platform; sweep), which exits 130 with one line saying what was
interrupted - never a traceback, never click's ``Aborted!`` - and leaves no process running
(no worker, fork server or resource tracker). An interrupted sweep writes its table: the
finished runs, the others with status ``interrupted``; a second Ctrl-C changes nothing.

No outcome depends on speed: each child says "running" from inside its run (a patched function
of the run, or a sweep worker's flyer) and waits there; only then does the parent send SIGINT,
as a terminal does, to the child's whole process group. Timeouts are hang guards only."""
from __future__ import annotations

import os
import signal
import textwrap

import pytest
from click.testing import CliRunner

from interrupting import INSIDE, TESTS_ON_PATH, assert_interrupted, interrupt, kss747
from kss747 import cli, sweep

COMMANDS = {
    "fly": ("sigma2.tiers", "call", 1, ["fly", "--scenario", "aileron-step", "--seconds", "600"]),
    "fly-jsbsim": ("kss747.aircraft.recorder", "FrameReader.frame", 50,  # between JSBSim frames
                   ["fly", "--scenario", "roll", "--seconds", "20"]),
    "compare": ("kss747.washout", "run_as_written", 1,
                ["compare", "--scenario", "rest", "--seconds", "1"]),
    "timing": ("sigma2.tiers", "call", 1, ["timing", "--scenario", "rest", "--seconds", "1"]),
    "platform": ("kss747.platform.description", "single_dof_limits", 1, ["platform"]),
}


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_every_command_stops_on_one_ctrl_c(tmp_path, name):
    """The flown scenario is generated (an empty flight cache), so Ctrl-C reaches it between
    two JSBSim steps; the others stop inside the engine, the reference models, the base."""
    module, function, nth, args = COMMANDS[name]
    script = INSIDE + f"inside({module!r}, {function!r}, {nth})\n" + kss747(*args)
    status, out, err = interrupt(script, env={"KSS747_CACHE": str(tmp_path / "cache")})
    assert_interrupted(status, err, args[0])
    assert out == "running\n", out               # nothing printed as if the run had ended


IMPORTING = textwrap.dedent('''
    import sys

    class Wait:
        """Says "running" when kss747.outputs is about to be imported (by kss747.cli), and
        waits there for the parent's line."""
        def find_spec(self, name, path=None, target=None):
            if name == "kss747.outputs":
                sys.meta_path.remove(self)
                print("running", flush=True)
                sys.stdin.readline()
            return None
    sys.meta_path.insert(0, Wait())
''')


def test_ctrl_c_while_the_program_still_imports():
    """Before ``kss747.cli.cli`` runs (its modules take a second or more to import on a busy
    machine): the program's own first line handles Ctrl-C; one line, exit 130."""
    status, out, err = interrupt(IMPORTING + kss747("fly", "--seconds", "1"))
    assert_interrupted(status, err, "fly")
    assert err == "interrupted (Ctrl-C): kss747 fly stopped\n", err


def sweep_spec(runs: int) -> str:
    values = ", ".join(f"{-0.01 * (i + 1):.2f}" for i in range(runs))
    return (f'seconds = 0.5\nscenarios = ["rest"]\n[[variants]]\nname = "k"\n'
            f'constants = {{ KX1 = [{values}] }}\n')


def sweep_script(out: str, spec: str) -> str:
    """The kss747 sweep of ``spec`` with two workers and ``blocking_flyers.printing``; the
    sweep's own process says "received 2" when both finished runs have reached it."""
    return textwrap.dedent("""
        import os
        import sys
        import blocking_flyers
        from kss747 import sweep
        original = sweep.run_sweep

        def run_sweep(plan, progress, **kwargs):
            got = [0]

            def tick(n):
                progress(n)
                got[0] += n
                if got[0] == blocking_flyers.FINISHED:
                    os.write(1, f"received {got[0]}\\n".encode())
            return original(plan, progress=tick, flyer=blocking_flyers.printing, **kwargs)
        sweep.run_sweep = run_sweep
    """) + kss747("sweep", spec, "--workers", "2", "--out", out)


@pytest.mark.parametrize("signals, group, runs", [(1, True, 6), (2, True, 6), (1, False, 6),
                                                  (1, True, 3)])
def test_an_interrupted_sweep_writes_its_finished_runs(tmp_path, signals, group, runs):
    """The reproducer, speed-independent: two runs flown, then each worker inside a
    run (or, of 3 runs, one inside a run and one idle); Ctrl-C (once or twice, to the group or
    to the sweep's process alone): the workers are ended at once, the table holds the two
    flown runs and the others as 'interrupted', and the line says so. Before: the workers
    flew on, 'Aborted!', exit 1, no table; twice: a hang."""
    spec, out = tmp_path / "s.toml", tmp_path / "t.csv"
    spec.write_text(sweep_spec(runs))
    ready = ("running 2", "running 3", "received 2") if runs > 3 else ("running 2", "received 2")
    status, printed, err = interrupt(sweep_script(str(out), str(spec)), env=TESTS_ON_PATH,
                                     ready=ready, signals=signals, group=group)
    line = assert_interrupted(status, err, "sweep")
    assert line.endswith(f"; 2 of {runs} runs finished; table written to {out}; {runs - 2} not "
                         "flown (status interrupted)"), line
    table = sweep.read_csv(out.read_text())
    assert table.column("status") == ["ok", "ok"] + ["interrupted"] * (runs - 2)
    assert table.column("frames") == [10, 10] + [None] * (runs - 2)
    assert table.column("error")[2:] == [sweep.NOT_FLOWN["error"]] * (runs - 2)
    assert "Traceback" not in printed


def test_in_process_callers_get_their_handler_back(monkeypatch):
    """``cli([...])`` in a process that goes on (here pytest's): an interrupted command exits
    130 with its line, and the caller's SIGINT handler is in place again afterwards."""
    from kss747 import harness

    def stop(*args, **kwargs):
        raise KeyboardInterrupt
    monkeypatch.setattr(harness, "fly", stop)
    before = signal.getsignal(signal.SIGINT)
    result = CliRunner().invoke(cli.cli, ["timing", "--scenario", "rest", "--seconds", "1"])
    assert result.exit_code == 130 and "Aborted!" not in result.output
    assert result.output.strip().splitlines() == ["interrupted (Ctrl-C): kss747 timing stopped"]
    assert signal.getsignal(signal.SIGINT) is before


def test_a_worker_process_ignores_sigint():
    """A terminal's Ctrl-C reaches the whole process group: a sweep's worker, launched with
    SIGINT held (kss747.interrupts.held), starts with it blocked and goes on until its sweep
    ends it; so no worker prints a KeyboardInterrupt traceback or dies before its sweep
    decides."""
    from kss747.sweep import running
    with running._pool(1) as pool:
        pid = pool.submit(os.getpid).result()
        os.kill(pid, signal.SIGINT)
        assert pool.submit(os.getpid).result() == pid
