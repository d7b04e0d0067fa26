name: pos
