name: floating
