"""LMI regions (Chilali-Gahinet, thesis (5.34)-(5.37)) against closed-form membership, and
region / r_max constraints on a generic plant checked independently."""

import numpy as np
import pytest

from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.regions import check_poles, disk, half_plane, horizontal_strip, min_damping, vertical_strip
from dpdesign.control.lmi.synthesis import LmiSynthesiser

from lmi_reference import rotation_plant

POINTS = [complex(x, y) for x in (-5.0, -1.0, -0.3, 0.2) for y in (0.0, 0.5, 2.0, -3.0)]


@pytest.mark.parametrize("piece, inside", [
    (half_plane(0.5), lambda z: z.real < -0.5),
    (disk(2.0, 1.0), lambda z: abs(z + 1.0) < 2.0),
    (min_damping(0.6), lambda z: z.real < 0 and -z.real / abs(z) > 0.6),
    (vertical_strip(0.5, 2.0), lambda z: -2.0 < z.real < -0.5),
    (horizontal_strip(1.0), lambda z: abs(z.imag) < 1.0),
])
def test_region_membership_closed_form(piece, inside):
    for z in POINTS:
        assert (piece.margin(z) < 0) == inside(z), (piece.label, z)


def test_region_promises_hold_independently():
    p = rotation_plant()
    region = (half_plane(0.05), min_damping(0.7), disk(5.0))
    r = LmiSynthesiser(p, DesignGoals("hinf", region=region)).solve()
    poles = np.linalg.eigvals(p.A - p.B_u @ r.K)
    assert np.all(poles.real < -0.05)                       # decay rate, closed form
    assert np.all(-poles.real / np.abs(poles) > 0.7)        # damping
    assert np.all(np.abs(poles) < 5.0)                      # bandwidth
    assert check_poles(poles, region).ok                    # the region code agrees with the closed forms
