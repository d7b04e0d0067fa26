# Preset values live in wam.sim.humanoid.PRESETS; set a key here or on the command line
# (body.height=1.9) to override one.
name: standard
