"""The mechanism wing: constraint Jacobian, mobility analysis, causes of dependency, second order, report.

Data path: :class:`mobility.model.Model` → :mod:`.constraints` (the sparse constraint Jacobian and
its blocks) → :mod:`.analysis` (count, rank, dependent constraints, self-stresses, motions) with
:mod:`.causes` (why constraints repeat) and :mod:`.second_order` → :mod:`.report` (text and JSON).
"""
