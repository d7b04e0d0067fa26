name: still
