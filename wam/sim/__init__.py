"""MuJoCo simulation: Baxter, parametric humanoids, scene assembly, joint controller."""
