"""Modes of the second-order form (msd_second_order.h)."""
import numpy as np

from ._msd import second_order_eigenvalues


def modes(sim, loads=True):
    """The modes of the linearisation about the sim's steady motion.

    Returns a dict: 'form' (Sim.second_order's dict: M, D, G, K, N, H, h0, f, omega),
    'eigenvalues' (2 f complex, msd_second_order_eigenvalues' order: increasing modulus),
    and for the oscillatory modes (imaginary part > 0): 'frequency' (damped frequency,
    rad/s), 'damping' (ratio -Re s / |s|) and 'time_constant' (-1 / Re s, s: negative for a
    growing mode; inf where Re s is exactly 0), in the eigenvalues' order. Real parts within
    round-off of 0 (a rigid spin's pair, ~1e-16 |s|) are noise: compare with |s|. The joint
    rates of the state must be zero (msd.Error MSD_ERR_NOT_STEADY otherwise).
    """
    so = sim.second_order(loads=loads)
    s = second_order_eigenvalues(so["M"], so["D"], so["G"], so["K"], so["N"])
    osc = s[s.imag > 0]
    with np.errstate(divide="ignore"):
        tc = np.where(osc.real != 0, -1.0 / np.where(osc.real != 0, osc.real, 1.0), np.inf)
    return {"form": so, "eigenvalues": s, "frequency": osc.imag,
            "damping": -osc.real / np.abs(osc), "time_constant": tc}
