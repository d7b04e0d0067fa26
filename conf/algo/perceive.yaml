# algo=fast plus the two switches the diagnosis runs found make the policy use what it sees
# (docs/diagnosis.md): observations standardised with scales measured before training, and a
# critic with its own LSTM (the paper's shared LSTM detaches the value head's input, so the
# critic explained ~20 % of the return variance and the advantages drowned any benefit of
# perception). Used by the `wide` experiments (sweeps/wide.yaml).
defaults:
  - fast
  - _self_
name: perceive
obs_norm: data
critic: separate
