name: wl
