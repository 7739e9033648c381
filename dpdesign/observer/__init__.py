"""Wave-filtering observers of thesis chapter 4.

Modules: :mod:`.wave` (wave models), :mod:`.model` (simplified observer 4.4), :mod:`.tuning`
(notch pole placement 4.4.3), :mod:`.consistent` (4.3 observer and structured-P certificate),
:mod:`.assumptions`, :mod:`.spec` (the typed spec), :mod:`.synth` (design and certificates),
:mod:`.linear` (the linear observer the loop consumes), :mod:`.plotdata` (Fig. 4.4 data).
"""
