"""Shared scaffolding of the CLI tests: run `mrio`, collect failed checks, exit non-zero at the end."""
import socket
import subprocess
import sys
import time


class CliTest:
    def __init__(self, mrio, timeout=600):
        self.mrio, self.timeout, self.failures = mrio, timeout, []

    def run(self, *args):
        """Runs `mrio ARGS`; returns (exit code, stdout, stderr)."""
        p = subprocess.run([self.mrio, *args], capture_output=True, text=True, timeout=self.timeout)
        return p.returncode, p.stdout, p.stderr

    def check(self, cond, what):
        if not cond:
            self.failures.append(what)
            print("FAIL:", what)

    def finish(self):
        if self.failures:
            print(f"{len(self.failures)} failures")
            sys.exit(1)
        print("ok")


def from_argv(timeout=300):
    """The usual `TEST MRIO SOURCE_DIR WORK_DIR` arguments: returns (mrio, source dir, work dir emptied and
    created, a CliTest)."""
    import os
    import shutil
    mrio, src, work = sys.argv[1], os.path.abspath(sys.argv[2]), sys.argv[3]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    return mrio, src, work, CliTest(mrio, timeout=timeout)


def free_port():
    """A TCP port on localhost nothing listens on now (for a daemon the test starts)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(what, cond, timeout=30.0, period=0.1):
    """Polls cond() until it is true; a daemon not up yet (connection refused) counts as false."""
    end = time.time() + timeout
    while time.time() < end:
        try:
            if cond():
                return True
        except (ConnectionRefusedError, OSError):
            pass
        time.sleep(period)
    raise RuntimeError(f"timed out waiting for {what}")
