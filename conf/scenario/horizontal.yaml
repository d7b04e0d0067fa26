name: horizontal
