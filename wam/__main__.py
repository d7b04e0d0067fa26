"""``python -m wam``: the list of every command (``wam.commands.COMMANDS``)."""

import sys

from wam.commands import main

if __name__ == "__main__":
    sys.exit(main())
