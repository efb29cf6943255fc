"""The seeded fuzzer (fuzz.py) in a child process, so that an abort or a hang is a failure
and not the end of the test run: 100 000 calls by default, POSEREG_FUZZ_CALLS for more
(`cargo xtask fuzz N`)."""

import json
import os
import pathlib
import subprocess
import sys

FUZZER = pathlib.Path(__file__).with_name("fuzz.py")
CALLS = int(os.environ.get("POSEREG_FUZZ_CALLS", "100000"))


def test_random_call_sequences_never_abort_hang_or_break_the_rules():
    r = subprocess.run([sys.executable, str(FUZZER), "--calls", str(CALLS), "--seed", "20261213"],
                       capture_output=True, text=True, timeout=1800)
    assert r.returncode == 0, f"exit {r.returncode}: {r.stderr[-2000:]}"
    summary = json.loads(r.stdout)
    print(f"fuzzer: {summary}")
    assert summary["calls"] == CALLS
    assert set(summary["statuses"]) <= {"0", "1", "2", "3"}, "no fmi2Fatal"
    assert all(int(summary["statuses"].get(s, 0)) > 0 for s in ("0", "1", "2", "3")), "every outcome was exercised"
