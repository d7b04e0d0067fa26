"""Moved: this name is the module ``wam.protocols.video`` (kept for the importers
not yet moved; every new import goes to ``wam.protocols``)."""

import sys

from wam.protocols import video

sys.modules[__name__] = video
