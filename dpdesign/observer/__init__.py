"""Wave-filtering observers of thesis chapter 4.

Modules: :mod:`.wave` (wave models, JONSWAP), :mod:`.model` (simplified observer
4.4), :mod:`.tuning` (notch pole placement 4.4.3), :mod:`.consistent` (4.3
observer and structured-P certificate), :mod:`.assumptions`, :mod:`.spec`,
:mod:`.gainfile`, :mod:`.plotdata`, :mod:`.plots`, :mod:`.synth`.
"""

from dpdesign.observer.synth import ObserverSynthResult, synthesize_observer

__all__ = ["ObserverSynthResult", "synthesize_observer"]
