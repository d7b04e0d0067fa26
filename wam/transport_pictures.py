"""Moved: this name is the module ``wam.protocols.transport_pictures`` (kept for the importers
not yet moved; every new import goes to ``wam.protocols``)."""

import sys

from wam.protocols import transport_pictures

sys.modules[__name__] = transport_pictures
