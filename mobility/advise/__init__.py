"""Design advice: the step after the diagnosis.

* :mod:`mobility.advise.relax` — joint substitutions that make an
  over-constrained mechanism exactly constrained, each verified by
  re-analysis;
* :mod:`mobility.advise.conditions` — the geometric conditions a
  mechanism's mobility depends on, found by generic perturbation;
* :mod:`mobility.advise.grasp_advice` — contacts a force-closed grasp can
  lose, and where one added contact would close an open one (its candidate
  points on the object's surface from :mod:`mobility.advise.surface`);
* :mod:`mobility.advise.advice` — the three together: the JSON and text of
  ``mobility advise`` (CLI.md).

The method and its references are in ``docs/advise.md``.
"""
