"""Thin script of the convergence protocol: `python studies/convergence.py [--json] [options]`.

The same as `workbench converge --protocol studies/convergence.toml ...` (one function, no copy).
"""

import sys
from pathlib import Path

from workbench.commands.main import main

if __name__ == "__main__":
    sys.exit(
        main(["converge", "--protocol", str(Path(__file__).with_suffix(".toml")), *sys.argv[1:]])
    )
