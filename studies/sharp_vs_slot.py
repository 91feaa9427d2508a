"""Thin script of the sharp_vs_slot study: `python studies/sharp_vs_slot.py [--quick] [--jobs N] [--scheduler ADDR] [--json]`.

The same as `workbench study studies/sharp_vs_slot.toml ...` (one function, no second copy).
"""

import sys
from pathlib import Path

from workbench.commands.study import main_for_study

if __name__ == "__main__":
    sys.exit(main_for_study(Path(__file__).with_suffix(".toml"), sys.argv[1:]))
