name: upright
