"""python-can for the interoperability checks (tests/tools/io/check_python_can.py,
tests/vcan/check_logs.py): python-can is an implementation of the candump format independent of
the project's, and these checks are about agreeing with it, so a missing python-can is a failure,
never a skip.

python-can lives in Debian's python3-can for /usr/bin/python3; another python3 first in PATH
(pyenv) may lack it, so the script re-executes itself under /usr/bin/python3 then."""
import os
import sys


def require():
    """The python-can module; re-executes the script under /usr/bin/python3, or exits 1."""
    try:
        import can
        return can
    except ImportError:
        if os.path.exists("/usr/bin/python3") and \
                os.path.realpath(sys.executable) != os.path.realpath("/usr/bin/python3") and \
                not os.environ.get("WINDHOVER_NO_REEXEC"):
            os.environ["WINDHOVER_NO_REEXEC"] = "1"
            os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
        print("FAIL: python-can (Debian python3-can) is not installed")
        sys.exit(1)
