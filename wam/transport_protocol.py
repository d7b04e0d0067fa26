"""Moved: this name is the module ``wam.protocols.transport_protocol`` (kept for the importers
not yet moved; every new import goes to ``wam.protocols``)."""

import sys

from wam.protocols import transport_protocol

sys.modules[__name__] = transport_protocol
