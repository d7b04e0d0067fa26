"""Moved: this name is the module ``wam.protocols.generalization`` (kept for the importers
not yet moved; every new import goes to ``wam.protocols``)."""

import sys

from wam.protocols import generalization

sys.modules[__name__] = generalization
