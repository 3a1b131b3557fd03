"""The studies behind the reports: one module per study, each run as
``python -m studies.NAME`` (``--help`` lists its options).

This package is not the library: it is never installed and ``fkmujoco`` never imports
it. A study reaches the game, the learners and the experiment machinery through the
library's public names, reads and writes the results under ``runs/`` (its defaults are
relative to this repository's root), and is smoke-tested by ``tests/test_studies_*.py``.

Modules: ``transects`` (the reward transects' kicks) and ``transect_report`` (their
summary and figures), ``pass_calibration`` (the pass score fitted to outcomes),
``controls`` (the learning study's controls on the truth maps), ``reproduce`` (the last
step of ``runs/paper/reproduce.sh``), ``early_stop`` (does stopping at the referee's
decision change a reward), ``compare_kickers`` (two kickers' truth maps side by side),
``learn_surrogate`` (GP-UCB on another plan set's maps), ``receiver_marking`` (is the
kicker's receiver marked, before the kick and in flight), ``ideal_bounds`` and
``positive_family`` (the ideal-learner bound beside every control, the positive-control
family), ``design_learning`` (the learners on the plan set the simulator designed),
``plan_sets`` (the largest-lead subsets of every mapped plan, and the learners there);
``stats``, ``window`` and ``_cli`` are what they share.
"""
