"""Wave-filtering observers of thesis chapter 4.

Modules: :mod:`.wave` (wave models), :mod:`.model` (simplified observer 4.4), :mod:`.tuning`
(notch pole placement 4.4.3), :mod:`.consistent` (4.3 observer and structured-P certificate),
:mod:`.assumptions`, :mod:`.spec` (the typed spec), :mod:`.synth` (design and certificates),
:mod:`.linear` (the linear observer the loop consumes), :mod:`.plotdata` (Fig. 4.4 data).

The public functions (``__all__``) are attributes of the package, loaded on first use (PEP 562) so
that importing one module of the package loads no other; they carry numpydoc sections with
runnable examples.
"""

from dpdesign.core.lazy import lazy_attributes

#: the module of each public function
_HOME = {"design_observer": "synth", "free_gains": "tuning", "make_wave_model": "wave"}
__all__ = sorted(_HOME)

__getattr__, __dir__ = lazy_attributes(__name__, _HOME, globals())
