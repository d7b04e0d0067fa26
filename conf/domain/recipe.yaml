# The recipe's training domain (the default, conf/config.yaml): the paper's protocol (placement
# and wave phase only) on a 0.50 m placement square instead of the paper's 0.40 m, so the policy
# meets the test square's edges in training (docs/recipe.md). It randomises nothing else, so it
# keeps the paper domain's name: a run records domain.name=paper with domain.square=0.5.
name: paper
square: 0.50                    # m
