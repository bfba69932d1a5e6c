"""Ctrl-C stops a long computation: KeyboardInterrupt is raised while the shell code runs
(the work runs on a worker thread with the GIL released; the caller polls for signals)."""

import signal
import subprocess
import sys
import textwrap

#: Far longer than the interrupt needs (it is raised within one 50 ms poll), far shorter than
#: the computation (a sweep of shell runs at the paper's resolution: minutes per point).
WAIT_S = 120


def test_sigint_raises_keyboard_interrupt_during_shell_runs():
    script = textwrap.dedent("""
        import sys, deltac
        cosmo = deltac.Cosmology.wmap7()
        print("start", flush=True)
        try:
            deltac.delta_c(cosmo, [0.0, 1.0, 2.0, 3.0], deltac.PowerLaw(1.0, 3.0),
                           deltac.NFW(5.0), method="shells",
                           shells={"count": 10000, "safety": 1e-4})
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(3)
        print("finished", flush=True)
    """)
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, stdin=subprocess.DEVNULL)
    assert p.stdout.readline().strip() == "start"
    # Let the worker start its shell runs, then press Ctrl-C.
    try:
        p.wait(timeout=1.0)
    except subprocess.TimeoutExpired:
        pass
    p.send_signal(signal.SIGINT)
    try:
        out, err = p.communicate(timeout=WAIT_S)
    except subprocess.TimeoutExpired:
        p.kill()
        raise AssertionError("Ctrl-C did not stop the computation")
    assert "interrupted" in out, (out, err)
    assert p.returncode == 3
