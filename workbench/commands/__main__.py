"""``python -m workbench.commands ARGS``: the ``workbench`` command from a source tree."""

import sys

from workbench.commands.main import main

sys.exit(main())
