# The one list of the report's targets, read by wam/report/targets.py.
#
# claims: the paper's claims, one row each of the summary table (the first lines of
#   reports/README.md). ``path``: a number of results.json["protocols"][<protocol>] (a
#   distribution over seeds, wam/report/stats.py); ``paper``: where the paper's number is in
#   paper_reference.json (a list of paths: their difference); ``goal``: the number the 95 %
#   interval is compared with (``paper``: the paper's number); ``at_most``: lower is better.
#   An ``ordering`` row compares the observation modes W+L > W > P by a metric of
#   results.json["protocols"][<protocol>]["ordering"]: reproduced only when every pairwise
#   paired difference's interval excludes zero.
# horizontal: the horizontal hold (the paper shows it, gives no number): the goal of the
#   shipped horizontal policy's success, results.json["success"]["horizontal"]["mean"].
# generalization: the targets of the `wide` W+L policies (issue #13), read by
#   wam/report/generalization.py.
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
  - claim: "noise σ = 0 → 0.3 m, drop of mean final Γ_U"
    path: [noise, linking_drop]
    paper: [[noise, "0.0", linking, -1], [noise, "0.3", linking, -1]]
    goal: paper
    at_most: true
  - claim: "noise σ = 0 → 0.3 m, drop of success (points)"
    path: [noise, success_drop]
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
horizontal:
  goal: 95.0
generalization:
  table2: 95.0
  extrapolation_mean: 90.0
  extrapolation_min: 75.0
  drift_gap: 20.0
