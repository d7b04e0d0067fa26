# The paper's training protocol: per episode only the placement (uniform in the scenario's
# square, 0.40 m upright) and the wave phase vary. Every range below is null = not randomised.
name: paper
