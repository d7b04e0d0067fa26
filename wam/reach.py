"""Moved: this name is the module ``wam.protocols.reach`` (kept for the importers
not yet moved; every new import goes to ``wam.protocols``)."""

import sys

from wam.protocols import reach

sys.modules[__name__] = reach
