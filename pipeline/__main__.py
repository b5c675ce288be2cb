import os
import sys

from pipeline.cli import main

try:
    code = main()
    sys.stdout.flush()  # a buffered stdout meets the closed pipe here, not at exit
except KeyboardInterrupt:  # Ctrl-C outside a run's trials (a run stores its rows first)
    print("\ninterrupted", file=sys.stderr)
    sys.exit(130)
except BrokenPipeError:  # the output went into a reader that stopped early (e.g. `| head`)
    os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # nothing left to flush
    sys.exit(1)
sys.exit(code)
