"""Shared scaffolding of the CLI tests: run `mrio`, collect failed checks, exit non-zero at the end."""
import subprocess
import sys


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
