#!/usr/bin/python3
"""deploy/systemd/synergosd.service: `systemd-analyze verify` accepts it (with ExecStart pointing at
the build's synergosd, since the unit names the installed path), and `systemd-analyze security
--offline` rates its hardening at an exposure of at most 2.0 ("OK"; 10 is an unhardened service).
Exits 77 (skipped) where systemd-analyze is missing."""

import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def main():
    synergosd = sys.argv[1]
    if shutil.which("systemd-analyze") is None:
        print("SKIP: systemd-analyze is not installed")
        sys.exit(77)
    unit = open(os.path.join(ROOT, "deploy", "systemd", "synergosd.service")).read()
    assert "ExecStart=/usr/local/bin/synergosd " in unit, "the unit starts the installed synergosd"
    with tempfile.TemporaryDirectory() as work:
        path = os.path.join(work, "synergosd.service")
        with open(path, "w") as f:
            f.write(unit.replace("ExecStart=/usr/local/bin/synergosd ", "ExecStart=%s " % synergosd))
        v = subprocess.run(["systemd-analyze", "verify", path], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           text=True)
        # verify also reports on the machine's own units that the unit pulls in; only lines about
        # this unit count.
        ours = [line for line in v.stdout.splitlines() if "synergosd.service" in line]
        assert not ours, "systemd-analyze verify:\n" + "\n".join(ours)
        print("ok: systemd-analyze verify accepts the unit")
        s = subprocess.run(["systemd-analyze", "security", "--offline=true", path], stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True)
        m = re.search(r"Overall exposure level for synergosd.service: ([0-9.]+)", s.stdout)
        assert m, "no exposure level in:\n" + s.stdout[-2000:]
        exposure = float(m.group(1))
        assert exposure <= 2.0, "exposure %.1f > 2.0:\n%s" % (exposure, s.stdout)
        print("ok: hardening exposure %.1f (at most 2.0)" % exposure)


if __name__ == "__main__":
    main()
