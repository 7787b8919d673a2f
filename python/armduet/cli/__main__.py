"""``python -m armduet.cli``: the same as the ``armduet`` command."""

import sys

from armduet.cli import main

sys.exit(main())
