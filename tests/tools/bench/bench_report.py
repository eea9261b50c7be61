"""How the bench's process tests fail: the reason, then the tail of each program's log in the
run's folder (the folder is a temporary one, gone once the test ends)."""
import os
import sys

LOGS = ("cell.log", "vision.log", "firmware.log", "record.log")


def fail(msg, out=None):
    print("FAIL:", msg)
    if out:
        for log in LOGS:
            path = os.path.join(out, log)
            if os.path.exists(path):
                print(f"--- {log}\n" + open(path).read()[-3000:])
    sys.exit(1)
