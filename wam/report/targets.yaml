# The one list of the report's targets, read by wam/report/targets.py.
#
# claims: the paper's claims, one row each of the summary table (the first lines of
#   reports/README.md). ``path``: a number of results.json["protocols"][<protocol>] (a
#   distribution over seeds, wam/report/stats.py); ``paper``: where the paper's number is in
#   paper_reference.json (a list of paths: their difference); ``goal``: the number the 95 %
#   interval is compared with (``paper``: the paper's number); ``at_most``: lower is better.
#   ``every_seed``: a goal every seed must reach too; ``evaluate``: "not evaluated" without data.
#   An ``ordering`` row compares the observation modes W+L > W > P by a metric of
#   results.json["protocols"][<protocol>]["ordering"]: reproduced only when every pairwise
#   paired difference's interval excludes zero.
# horizontal: the horizontal hold (the paper shows it, gives no number): the goal of the
#   shipped horizontal policy's success, results.json["success"]["horizontal"]["mean"].
# generalization: the targets of the `wide` W+L policies (issue #13), read by
#   wam/report/generalization.py.
# cost: issue #13's cost target for the whole `nox -s reproduce` on the 2-core machine
#   (minutes; results.json["compute"]["target_min"]).
claims:
  - claim: "Table II standard body, success (%)"
    path: [table2, standard]
    paper: [[success, standard]]
    goal: paper
  - claim: "Table II slim body, success (%)"
    path: [table2, slim]
    paper: [[success, slim]]
    goal: paper
  - claim: "Table II stout body, success (%)"
    path: [table2, stout]
    paper: [[success, stout]]
    goal: paper
  - claim: "floating body, success (%)"
    path: [table2, floating]
    paper: [[success, floating]]
    goal: paper
  - claim: "noise σ = 0 m, mean final Γ_U"
    path: [noise, final_linking_0]
    paper: [[noise, "0.0", linking, -1]]
    goal: paper
  - claim: "noise σ = 0.3 m, mean final Γ_U"
    path: [noise, final_linking_0.3]
    paper: [[noise, "0.3", linking, -1]]
    goal: paper
  # Issue 25's noise target: σ = 0.3 m costs ≤ 0.08 of mean final Γ (the paper's own drop,
  # 1.78 → 1.70 as printed) and ≤ 5 points of success, paired seed by seed.
  - claim: "noise σ = 0 → 0.3 m, drop of mean final Γ_U"
    path: [noise, linking_drop]
    paper: [[noise, "0.0", linking, -1], [noise, "0.3", linking, -1]]
    goal: 0.08
    at_most: true
  - claim: "noise σ = 0 → 0.3 m, drop of success (points)"
    path: [noise, success_drop]
    goal: 5
    at_most: true
  # The paper's W+L curve (Fig. 6b) stays near 1.9 from about episode 600 on; its last point
  # (1.99) is one noisy value of it, so the goal is the plateau.
  - claim: "online evaluation, final Γ_U (W+L)"
    path: [online, wl]
    paper: [[online_eval, linking, -1]]
    goal: 1.9
  - claim: "ordering W+L > W > P, final-evaluation success"
    ordering: success
  - claim: "ordering W+L > W > P, mean training reward"
    ordering: reward
  - claim: "ordering W+L > W > P, Table II success (mean of the 4 conditions)"
    ordering: table2
  - claim: "ordering W+L > W > P, grid success (reachable conditions)"
    ordering: grid
  # Issue 25 §2's targets for W+L (the paper gives no such number). ``every_seed``: the goal
  # every seed's value must reach (the verdict names the seeds that miss and their values).
  - claim: "issue 25: Table II standard, every seed ≥ 98 %, mean ≥ 99 %"
    path: [table2, standard]
    goal: 99
    every_seed: 98
  - claim: "issue 25: Table II slim, every seed ≥ 98 %, mean ≥ 99 %"
    path: [table2, slim]
    goal: 99
    every_seed: 98
  - claim: "issue 25: Table II stout, every seed ≥ 96 %, mean ≥ 98 %"
    path: [table2, stout]
    goal: 98
    every_seed: 96
  - claim: "issue 25: floating, every seed ≥ 97 %, mean ≥ 99 %"
    path: [table2, floating]
    goal: 99
    every_seed: 97
  # ``evaluate``: rows a run has only after ``protocols=[generalization,controls]``; without
  # them the cell says "not evaluated" and the summary gives the command.
  - claim: "issue 25: it looks, open-loop gap on Table II's conditions (points, W+L)"
    path: [looks, wl, table2]
    goal: 20
    evaluate: true
  - claim: "issue 25: it looks, open-loop gap on the grid's drift conditions (points, W+L)"
    path: [looks, wl, drift]
    goal: 20
    evaluate: true
  - claim: "grid interpolation, success (%) (W+L)"
    path: [grid, wl, interpolation]
    evaluate: true
  - claim: "grid extrapolation, reachable conditions, success (%) (W+L)"
    path: [grid, wl, extrapolation]
    evaluate: true
horizontal:
  goal: 95.0
generalization:
  table2: 95.0
  extrapolation_mean: 90.0
  extrapolation_min: 75.0
  drift_gap: 20.0
cost:
  target_min: 150.0
