"""Beam data of Sec. 4 and their internal consistency.

The paper prints the section (1000 x 30 x 2.5 mm), E, I, rho, J_b, J_tot and
m_p. Some of these follow from others (I = b h^3 / 12, rho = density b h,
J_b = rho l^3 / 3, J_tot = (1 + J_m / (J_b n^2)) J_b); the ``beam_data``
reading chooses between the printed values and the derived ones.
"""

from dataclasses import dataclass

from ..errors import ParameterError, require_positive

BEAM_DATA_OPTIONS = ("printed", "derived")


@dataclass(frozen=True)
class BeamSection:
    """Geometry and material of the link (Sec. 4).

    Attributes
    ----------
    length, width, thickness : float
        Dimensions [m].
    E : float
        Young's modulus [N/m^2].
    density : float
        Material density [kg/m^3]; the paper only says "steel".
    """

    length: float
    width: float
    thickness: float
    E: float
    density: float

    def __post_init__(self):
        for name in ("length", "width", "thickness", "E", "density"):
            require_positive(name, getattr(self, name))

    @property
    def I(self):
        """Area moment of inertia b h^3 / 12 [m^4] (bending in the plane of rotation)."""
        return self.width * self.thickness ** 3 / 12.0

    @property
    def rho(self):
        """Mass per unit length, density * b * h [kg/m]."""
        return self.density * self.width * self.thickness


def hub_inertia(rho, length):
    """Moment of inertia of a uniform link about its clamped end, rho l^3 / 3 [kg m^2]."""
    return require_positive("rho", rho) * require_positive("length", length) ** 3 / 3.0


def total_inertia(J_b, motor_ratio):
    """J_tot = J_m / n^2 + J_b with J_m / (J_b n^2) = ``motor_ratio`` (Eq. 2, Sec. 4)."""
    if not motor_ratio >= 0:
        raise ParameterError(f"motor_ratio: expected a number >= 0, got {motor_ratio!r}")
    return (1.0 + motor_ratio) * J_b


@dataclass(frozen=True)
class BeamData:
    """The data a modal model is built from.

    Attributes
    ----------
    E, I, rho, length, J_b, J_tot, m_p : float
        SI units: N/m^2, m^4, kg/m, m, kg m^2, kg m^2, kg.
    reading : str
        ``"printed"`` or ``"derived"``.
    """

    E: float
    I: float
    rho: float
    length: float
    J_b: float
    J_tot: float
    m_p: float
    reading: str

    def modal_kwargs(self):
        """Keyword arguments for :func:`replication.modal.modal_model`."""
        return dict(E=self.E, I=self.I, rho=self.rho, length=self.length,
                    J_tot=self.J_tot, m_p=self.m_p)


def beam_data(section, printed, m_p, motor_ratio, reading):
    """Beam data under a ``beam_data`` reading.

    Parameters
    ----------
    section : BeamSection
        Dimensions, E and density.
    printed : dict
        The paper's printed ``I``, ``rho``, ``J_b``, ``J_tot`` in SI units.
    m_p : float
        Payload mass [kg].
    motor_ratio : float
        J_m / (J_b n^2) (the paper assumes 1).
    reading : {"printed", "derived"}
        ``"printed"`` takes I, rho, J_b, J_tot as printed; ``"derived"``
        computes them from the section, the density and ``motor_ratio``.

    Returns
    -------
    BeamData
    """
    if reading not in BEAM_DATA_OPTIONS:
        raise ParameterError(
            f"beam_data: expected one of {', '.join(BEAM_DATA_OPTIONS)}, got {reading!r}")
    if not m_p >= 0:
        raise ParameterError(f"m_p: expected a number >= 0, got {m_p!r}")
    if reading == "printed":
        I, rho, J_b, J_tot = (printed[k] for k in ("I", "rho", "J_b", "J_tot"))
    else:
        I, rho = section.I, section.rho
        J_b = hub_inertia(rho, section.length)
        J_tot = total_inertia(J_b, motor_ratio)
    return BeamData(E=section.E, I=I, rho=rho, length=section.length, J_b=J_b,
                    J_tot=J_tot, m_p=float(m_p), reading=reading)
