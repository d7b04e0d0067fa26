# One condition: the `drift` training domain itself (conf/domain/drift.yaml), with the controls.
# Used by the diagnosis runs (docs/diagnosis.md): does the policy use what it sees?
episodes: 100
control_episodes: 100
conditions:
  drift:
    kind: training
    drift_prob: 1.0
    drift_distance: [0.10, 0.15]
