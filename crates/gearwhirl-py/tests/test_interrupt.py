"""Ctrl-C (SIGINT) stops a long sweep cleanly: KeyboardInterrupt, finished points kept."""

import signal
import subprocess
import sys
import textwrap
import time

SCRIPT = textwrap.dedent(
    """
    import sys
    import gearwhirl as gw

    def progress(done, total):
        print("done", done, total, flush=True)

    try:
        # 40 points of 2 000 revolutions on one thread (about a second each): the whole sweep
        # takes tens of seconds, the stop after SIGINT one point.
        gw.bifurcation(param="s", from_=0.5, to=3.0, steps=40, threads=1, out=sys.argv[1],
                       set={"integration.transient_revolutions": 1992,
                            "integration.recorded_revolutions": 8},
                       progress=progress)
    except KeyboardInterrupt:
        print("interrupted", flush=True)
        sys.exit(3)
    print("finished", flush=True)
    """
)


def test_sigint_stops_sweep_and_keeps_points(tmp_path):
    out = tmp_path / "sweep"
    p = subprocess.Popen([sys.executable, "-c", SCRIPT, str(out)], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, cwd=tmp_path)
    # readline, not iteration: a file iterator reads ahead and would hide later lines.
    while True:
        line = p.stdout.readline()
        assert line, "the sweep ended before two points were done"
        if line.startswith("done 2 "):
            break
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    rest, err = p.communicate(timeout=60)
    stopped_after = time.monotonic() - sent
    assert p.returncode == 3, (rest, err)
    assert "interrupted" in rest
    # No wall-clock bound (it would fail under load): the sweep stopping before its end is
    # shown by the saved points below (fewer than 40, no manifest).
    print(f"stopped {stopped_after:.2f} s after SIGINT")
    saved = [f for f in (out / "points").rglob("*") if f.is_file()]
    assert 2 <= len(saved) < 40, len(saved)
    assert not (out / "manifest.json").exists()
