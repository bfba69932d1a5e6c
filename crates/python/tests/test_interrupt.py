"""Ctrl-C stops a long computation: KeyboardInterrupt is raised while the shell code runs
(the work runs on a worker thread with the GIL released; the caller polls for signals), and
the shell simulations themselves stop (they check the call's cancel flag at every step), so
no core keeps burning after the exception."""

import os
import signal
import subprocess
import sys
import textwrap

import pytest

#: Far longer than the interrupt needs (it is raised within one 20 ms poll), far shorter than
#: the computation (a sweep of shell runs at the paper's resolution: minutes per point).
WAIT_S = 120
#: CPU seconds the process may use during the second after the interrupt: the poll and the
#: interpreter's own work are milliseconds, while a shell simulation still running would use
#: the whole second on each of its threads.
IDLE_CPU_S = 0.3


def _threads(pid):
    """The number of threads of process `pid` (Linux's /proc)."""
    return len(os.listdir(f"/proc/{pid}/task"))


def _wait_for_more_threads(p, than):
    """Blocks until process `p` has more than `than` threads: the call's worker has started.
    Fails if the process ends first."""
    while _threads(p.pid) <= than:
        if p.poll() is not None:
            raise AssertionError(f"the script ended before the call started: {p.communicate()}")
        os.sched_yield()


@pytest.mark.skipif(not os.path.isdir("/proc/self/task"), reason="needs Linux's /proc")
def test_sigint_raises_keyboard_interrupt_during_shell_runs():
    script = textwrap.dedent("""
        import os, signal, sys, time, deltac
        # Ctrl-C raises KeyboardInterrupt as in a terminal, even where the launcher ignores
        # SIGINT (a job started in the background by a shell without job control)
        signal.signal(signal.SIGINT, signal.default_int_handler)
        cosmo = deltac.Cosmology.wmap7()
        print("start", len(os.listdir("/proc/self/task")), flush=True)
        try:
            deltac.delta_c(cosmo, [0.0, 1.0, 2.0, 3.0], deltac.PowerLaw(1.0, 3.0),
                           deltac.NFW(5.0), method="shells",
                           shells=deltac.Shells(count=10000, safety=1e-4))
        except KeyboardInterrupt:
            start = time.process_time()
            time.sleep(1.0)
            print("interrupted", time.process_time() - start, flush=True)
            sys.exit(3)
        print("finished", flush=True)
    """)
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, stdin=subprocess.DEVNULL)
    word, threads = p.stdout.readline().split()
    assert word == "start"
    # Press Ctrl-C once the call has started its worker thread (the script's own threads,
    # NumPy's included, are all counted when it prints "start").
    _wait_for_more_threads(p, than=int(threads))
    p.send_signal(signal.SIGINT)
    try:
        out, err = p.communicate(timeout=WAIT_S)
    except subprocess.TimeoutExpired:
        p.kill()
        raise AssertionError("Ctrl-C did not stop the computation")
    assert "interrupted" in out, (out, err)
    assert p.returncode == 3
    cpu = float(out.split("interrupted")[1].split()[0])
    assert cpu < IDLE_CPU_S, f"the shell runs went on after Ctrl-C: {cpu} s of CPU in 1 s"
