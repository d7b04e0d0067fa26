"""Learning agents: the paper's recurrent actor-critic and RecurrentPPO construction."""
