"""The `btverify` program's entry point (`python -m btverify` and the installed script).

It imports the command line only inside `main`, so that Ctrl-C while Python is still
importing btverify ends like Ctrl-C at any later moment: one line, exit code 130, no
traceback. (An interruption before this module runs, inside the interpreter's own
start-up, is Python's to report.)"""

import sys

EXIT_INTERRUPTED = 130


def main() -> int:
    try:
        from btverify.cli import main as command_line
    except KeyboardInterrupt:
        sys.stderr.write("btverify: interrupted\n")
        return EXIT_INTERRUPTED
    return command_line()
