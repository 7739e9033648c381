"""LMI state-feedback synthesis (thesis 5.3.2, 5.4): H-inf, H2, LMI pole regions and a
prescribed r_max, for DP plants with acceleration feedback and for any LTI plant.

Modules: :mod:`.plant` (the plant (5.29) and the DP plant (5.20)-(5.23), (5.44)),
:mod:`.regions` (LMI regions (5.34)-(5.37)), :mod:`.objectives` (design goals, the LMIs and
their float64 checks), :mod:`.conditioning` (scaling), :mod:`.conic` (the direct Clarabel /
SCS formulation), :mod:`.certificate` (the independent closed-loop check), the synthesis in its parts --
:mod:`.synthesis` (the orchestrator :class:`~.synthesis.LmiSynthesiser`: options, time budget,
strategy choice), :mod:`.strategies` (the solve strategies: Riccati optimum, central Riccati family,
gain-bound level search, the LMIs), :mod:`.problems` (the built problems), :mod:`.decode`
(decode-and-certify), :mod:`.second_stage` (the unique gain of :mod:`.unique`), :mod:`.diagnosis`
and :mod:`.advice` (infeasibility diagnosis and advice), :mod:`.context` and :mod:`.results` (the
interface and the result types) -- :mod:`.robust_synthesis` (one K over a loading set) and
:mod:`.design` (designs from typed specs).
"""
