"""wam: whole-arm manipulation learning in topology coordinates."""
