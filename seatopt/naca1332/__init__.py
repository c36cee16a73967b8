"""NACA Report 1332 itself: its equations, its charts and its seat design method.

:mod:`.formulas` holds the report's closed forms (Eqs. 4–8b, Figs. 6a, 11b, 14) and the
shock response spectrum, with the argument checks of :mod:`.checks`; :mod:`.design_chart`
the design method of Figs. 14–15 beside the exact answer, for a problem of
:mod:`.design_config`; :mod:`.charts` redraws the report's figures (:mod:`.figures`) and
checks its stated numbers (:mod:`.claims`), from the values of :mod:`.values`.
They use the physics below and nothing of the sizing solver.
"""
