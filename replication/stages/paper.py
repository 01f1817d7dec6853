"""The paper's data as the stages use them: registry values with config overrides."""

from ..model.beam import BeamSection
from ..model.plant import PlantParameters
from ..claims.registry import entry, parse_number, printed_plant_parameters
from ..settings import settings


def section(config, registry=None):
    """Beam section of Sec. 4 with the configured steel density."""
    config = settings(config)
    length, width, thickness = entry("beam.section", registry).si_value()
    return BeamSection(length=length, width=width, thickness=thickness,
                       E=entry("beam.E", registry).si_value(),
                       density=config.model.steel_density)


def printed_beam(registry=None):
    """I, rho, J_b, J_tot as printed in Sec. 4 (SI units)."""
    return {k: entry(f"beam.{k}", registry).si_value() for k in ("I", "rho", "J_b", "J_tot")}


def payload_mass(config, registry=None):
    """m_p: the config override, or the printed 0.25 kg."""
    config = settings(config)
    m = config.model.payload_mass
    return float(m) if m is not None else entry("beam.m_p", registry).si_value()


def uncertainty_box(config, registry=None):
    """Relative half-width of Eq. 37: the config override, or the printed 25 %."""
    config = settings(config)
    b = config.model.uncertainty_box
    return float(b) if b is not None else entry("eq37.box", registry).si_value()


def motor_ratio(registry=None):
    """J_m / (J_b n^2), "assumed to be the unit" (Sec. 4)."""
    return entry("beam.motor_ratio", registry).si_value()


def n_modes(registry=None):
    """Number of modes of the paper's model (2)."""
    return int(parse_number(entry("model.n_modes", registry).published))


def printed_plant(zeta=0.0, registry=None):
    """Nominal plant of Eqs. 31-36 as printed."""
    p = printed_plant_parameters(registry)
    return PlantParameters(p["beta"], p["eta"], p["omega"], zeta=zeta, label="nominal")


def weight_parameters(entry_id, registry=None):
    """The ``parameters`` of a printed formula (Eq. 38, Eq. 39)."""
    return dict(entry(entry_id, registry).parameters)


def spec(config, registry=None):
    """The spec of Sec. 4.2 (Eq. 39) from the registry, with the configured reading of
    "zero steady-state error" (``time_response.ss_error_fraction``).

    Returns
    -------
    dict
        ``overshoot`` bound [%], ``rise_time_printed`` [s], ``rise_time`` ("about" the printed
        value: the printed value times 1 + the entry's tolerance) [s], and
        ``ss_error_fraction`` (|e_ss| allowed, as a fraction of theta_d).
    """
    config = settings(config)
    rise = entry("spec.rise_time", registry)
    return {"overshoot": parse_number(entry("spec.overshoot", registry).published),
            "rise_time_printed": parse_number(rise.published),
            "rise_time": parse_number(rise.published) * (1 + rise.tolerance),
            "ss_error_fraction": float(config.time_response.ss_error_fraction)}
