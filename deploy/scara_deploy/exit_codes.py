"""The exit codes of the scripts in deploy/ and bench/ (docs/exit-codes.md has the one table, the
nodes' codes included: scara/dds/node_main.hpp). A script never invents another meaning for them."""
import sys

OK = 0
FAILED = 1       # the run or the operation started and failed: a process failed, a swap failed, interrupted
BAD_INPUT = 2    # refused before anything started: an option, a file or a value named in the message
SAFE_STOP = 3    # the loop stopped safely: divergence or a latched command-loss stop


def refuse(prog, message):
    """Bad input: says what and why on stderr, prefixed with the program, and exits BAD_INPUT."""
    print(f"{prog}: {message}", file=sys.stderr, flush=True)
    sys.exit(BAD_INPUT)
