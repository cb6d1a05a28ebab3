"""capsule.flight: atmospheres, deorbit and coast, Chapman and point-mass entry, pitching motion."""
from os import PathLike
from typing import Any, Optional, Sequence, Union, overload

import numpy as np
import numpy.typing as npt

from ._results import Results
from .aero import AeroTable

_Altitudes = Union[float, Sequence[float], npt.NDArray[np.float64]]

class Atmosphere:
    """An atmosphere model against geometric altitude (m): "us76" or "exponential"."""

    def __init__(
        self, model: str = "us76", *, rho0_kg_m3: Optional[float] = None, scale_height_m: Optional[float] = None
    ) -> None: ...
    @overload
    def density_kg_m3(self, altitude_m: float) -> float: ...
    @overload
    def density_kg_m3(self, altitude_m: _Altitudes) -> Union[float, npt.NDArray[np.float64]]: ...
    def state(self, altitude_m: _Altitudes) -> Results:
        """altitude_m, T_K, p_Pa, rho_kg_m3, a_mps, mu_Pa_s at each altitude (the altitudes' shape)."""
    def __call__(self, altitude_m: _Altitudes) -> Results:
        """The same as state(altitude_m)."""
    @property
    def name(self) -> str:
        """'us76' or 'exponential'."""
    @property
    def ceiling_m(self) -> float:
        """The highest altitude of the model, m."""

def atmosphere(altitude_m: _Altitudes, model: str = "us76") -> Results:
    """The atmosphere's state at the altitudes: `capsule atmosphere --json`'s rows as arrays."""

def sutherland_viscosity_Pa_s(temperature_K: float) -> float:
    """Sutherland's law of the standard, Pa s."""

def deorbit(
    *,
    apogee_altitude_m: Optional[float] = None,
    perigee_altitude_m: Optional[float] = None,
    orbit_altitude_m: Optional[float] = None,
    dv_m_s: float = 97.6,
    phi_deg: Optional[float] = None,
    inclination_deg: float = 30.0,
    altitudes_m: _Altitudes = [120000.0, 90000.0],
) -> dict[str, Any]:
    """The Euler-Hill deorbit checked against Kepler: the keys of `capsule deorbit --json`."""

def coast(
    *,
    apogee_altitude_m: Optional[float] = None,
    perigee_altitude_m: Optional[float] = None,
    orbit_altitude_m: Optional[float] = None,
    dv_m_s: float = 97.6,
    phi_deg: Optional[float] = None,
    inclination_deg: float = 30.0,
    altitudes_m: Optional[_Altitudes] = None,
) -> dict[str, Any]:
    """The Kepler coast after the burn: {'phi_deg', 'e', 'rows' (Results), 'j2_correction'}."""

def two_burn(
    *,
    orbit_altitude_m: Optional[float] = None,
    dv_m_s: float = 97.6,
    phi_deg: Optional[float] = None,
    impulse_Ns: float = 252663.0,
    mass_kg: float = 2177.56,
    propellant_kg: float = 100.0,
) -> dict[str, Any]:
    """The retro impulse split in two burns: the keys of `capsule coast --two-burn --json`."""

def entry(
    model: str = "chapman",
    *,
    apogee_altitude_m: Optional[float] = None,
    perigee_altitude_m: Optional[float] = None,
    orbit_altitude_m: Optional[float] = None,
    dv_m_s: float = 97.6,
    phi_deg: Optional[float] = None,
    inclination_deg: float = 30.0,
    ld: float = 0.19,
    ballistic_coefficient_m2_kg: float = 0.00146045,
    entry_altitude_m: float = 90000.0,
    end_altitude_m: float = 15000.0,
    u_bar: Optional[float] = None,
    gamma_deg: Optional[float] = None,
    junction: str = "u-offset",
    atmosphere: str = "exponential",
    heating: str = "chapman",
    nose_radius_m: float = 3.658,
    emissivity: float = 0.8,
    bank_deg: float = 0.0,
    aero_table: Union[AeroTable, str, PathLike[str], None] = None,
    mass_kg: float = 2178.0,
) -> dict[str, Any]:
    """The entry ("chapman", "chapman-rotating" or "point-mass"): `capsule entry --json`'s keys and
    "history" (Results with the columns of `capsule entry --csv`)."""

def pitch(
    model: str = "linear",
    *,
    scenario: str = "gemini-xii",
    derivatives: str = "report",
    damping_bracket: Optional[float] = None,
    cm_alpha: Optional[float] = None,
    cl_alpha: Optional[float] = None,
    cmq_plus_cmalphadot: Optional[float] = None,
    cmq_plus_cmalphadot_2VD: Optional[float] = None,
    diameter_m: Optional[float] = None,
    alpha_trim_deg: Optional[float] = None,
    control: str = "none",
    control_period_s: float = 0.01,
    moment_arm_m: float = 0.0,
    isp_s: float = 0.0,
    amplitude0_deg: float = 10.0,
    tables: Union[str, PathLike[str], None] = None,
    afterbody: str = "newtonian",
    ld: float = 0.19,
    roll_start_s: float = 170.0,
    roll_rate_deg_s: float = 15.0,
    ballistic_coefficient_m2_kg: float = 0.00146045,
    mass_kg: float = 2178.0,
    Iy_kg_m2: Optional[float] = None,
    entry_altitude_m: float = 90000.0,
    end_altitude_m: float = 15000.0,
    inclination_deg: float = 30.0,
    atmosphere: str = "us76",
    output_interval_s: float = 0.02,
    max_time_s: float = 3600.0,
    fit_window_s: float = 80.0,
) -> dict[str, Any]:
    """The Gemini XII pitching motion ("linear" or "nonlinear"): `capsule pitch --json`'s keys and
    "history" (the columns of `capsule pitch --csv`), "extrema", "envelope", "slowly_varying"."""
