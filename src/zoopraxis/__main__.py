"""``python -m zoopraxis ...``: the same as the ``zoopraxis`` command."""

import sys

from zoopraxis.cli.main import main

if __name__ == "__main__":
    sys.exit(main())
