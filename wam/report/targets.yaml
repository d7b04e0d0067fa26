# The project's reproduction targets (the paper's numbers or better, same protocol),
# read by wam/report/targets.py for the report's Targets section.
#
# numbers: a value of results.json (``path``: its keys; -1 = the last element) that must
#   reach ``goal`` (>=). orderings: the observation modes ranked by a training statistic
#   of results.json's ``training`` (``mean``, shown ± ``std``, times ``scale``, with
#   ``digits`` decimals and ``unit``) must follow the paper's order (W+L > W > P).
# finding: the file in findings/ with the cause of a miss as far as it was found (shown
#   under the table only when the target is missed; its '# ' line names it).

numbers:
  - label: "success, standard (%)"
    path: ["success", "standard", "mean"]
    goal: 99.0
    finding: success-standard.md
  - label: "success, slim (%)"
    path: ["success", "slim", "mean"]
    goal: 98.0
    finding: success-slim.md
  - label: "success, stout (%)"
    path: ["success", "stout", "mean"]
    goal: 95.0
    finding: success-stout.md
  - label: "success, floating (%)"
    path: ["success", "floating", "mean"]
    goal: 100.0
    finding: success-floating.md
  - label: "success, horizontal (%)"
    path: ["success", "horizontal", "mean"]
    goal: 95.0
    finding: success-horizontal.md
  - label: "mean final Γ_U, σ = 0 m"
    path: ["noise", "0.0", -1]
    goal: 1.78
    finding: noise-sigma0.md
  - label: "mean final Γ_U, σ = 0.3 m"
    path: ["noise", "0.3", -1]
    goal: 1.7
    finding: noise-sigma0.3.md
  - label: "online eval Γ_U by 2000 episodes (W+L)"
    path: ["online_eval", "wl", "linking", -1]
    goal: 1.9
    finding: online-eval.md

orderings:
  - label: "ablation ordering of reward curves (mean reward over training ± s.d. over seeds)"
    mean: reward_curve_mean
    std: reward_curve_std
    scale: 1.0
    unit: ""
    digits: 2
    finding: ablation-ordering.md
  - label: "ablation ordering by final success (± s.d. over seeds)"
    mean: success_rate_mean
    std: success_rate_std
    scale: 100.0
    unit: " %"
    digits: 1
    finding: ablation-ordering.md
