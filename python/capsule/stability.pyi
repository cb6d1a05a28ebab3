"""capsule.stability: afterbody models, dynamic derivatives, the virtual wind tunnel."""
from collections.abc import Sequence
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from ._results import Results
from .geometry import Mesh

_ArrayLike = npt.ArrayLike
_Afterbody = str | AfterbodyModel

class AfterbodyModel:
    """An afterbody model: "newtonian", "reattachment[:turn_deg=N,q_ratio=E,edge_mach=M,base_cp=C]", "table:FILE"."""
    def __init__(self, text: str = "newtonian") -> None: ...
    @property
    def kind(self) -> Literal["newtonian", "reattachment", "table"]: ...
    @property
    def turn_deg(self) -> float | None:
        """The given turn of the shear layer, deg (None: Prandtl-Meyer or not a reattachment model)."""
    @property
    def q_ratio(self) -> float | None:
        """The given dynamic-pressure ratio eta (None: from the expansion or not a reattachment model)."""
    @property
    def edge_mach(self) -> float: ...
    @property
    def base_cp(self) -> float: ...

class SplitTable:
    """C_S, x_S and the afterbody's C_m over (alpha_S, alpha_N): arrays (nS, nN)."""
    @property
    def alpha_S_deg(self) -> np.ndarray: ...
    @property
    def alpha_N_deg(self) -> np.ndarray: ...
    @property
    def CS(self) -> np.ndarray: ...
    @property
    def xS_m(self) -> np.ndarray: ...
    @property
    def Cm(self) -> np.ndarray: ...
    def write(self, path: str) -> None:
        """Writes the CSV alpha_S_deg,alpha_N_deg,CS,xS_m."""

class DampingTable:
    """Per Mach number the stable trim and the dynamic derivatives there (c/V, per rad)."""
    @staticmethod
    def read(path: str) -> DampingTable: ...
    def write(self, path: str) -> None: ...
    @property
    def rows(self) -> Results:
        """mach, alpha_trim_deg, CL_alpha_per_rad, Cm_alpha_per_rad, Cmq_cV, Cmalphadot_cV, Cmq_plus_Cmalphadot_cV."""
    def at(self, mach: float) -> dict[str, float | bool]:
        """The row at a Mach number (linear in Mach; 'clamped' when an end row was held)."""
    @property
    def ref_area_m2(self) -> float: ...
    @property
    def ref_length_m(self) -> float: ...
    @property
    def cg_m(self) -> np.ndarray: ...
    @property
    def afterbody(self) -> str: ...
    description: str
    diameter_m: float | None
    diameter_source: str

class TunnelRun:
    """A wind-tunnel campaign: summary (the keys of `capsule tunnel --json`) and the first run's wind-on record."""
    @property
    def summary(self) -> dict[str, Any]: ...
    @property
    def method(self) -> Literal["free", "forced"]: ...
    @property
    def t_s(self) -> np.ndarray: ...
    @property
    def theta_deg(self) -> np.ndarray: ...
    @property
    def torque_Nm(self) -> np.ndarray | None: ...
    @property
    def fit(self) -> dict[str, float] | None: ...
    def __getitem__(self, key: str) -> Any: ...
    def keys(self) -> Any: ...

class SplitBody:
    """The capsule split into front panel (heat_shield, shoulder) and afterbody (afterbody, base)."""
    def __init__(self, mesh: Mesh, shadow: str = "centroid", name: str = "mesh") -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def x_N_m(self) -> float: ...
    @property
    def num_afterbody_panels(self) -> int: ...
    @property
    def diameter_m(self) -> float: ...
    @property
    def rim(self) -> dict[str, np.ndarray]: ...
    def coefficients(self, alpha_deg: _ArrayLike, *, afterbody: _Afterbody = "newtonian", mach: float | None = None,
                     cg_m: _ArrayLike | None = None, ref_area_m2: float | None = None,
                     ref_length_m: float | None = None, case: str | None = None, gamma: float | None = None,
                     cp_max: str | None = None, leeward: str = "zero") -> Results:
        """The whole capsule's coefficients under an afterbody model (`capsule aero --afterbody --json`)."""
    def afterbody_force(self, alpha_S_deg: float, alpha_N_deg: float | None = None, *, afterbody: _Afterbody = "newtonian",
                        mach: float | None = None, cg_m: _ArrayLike | None = None, ref_area_m2: float | None = None,
                        ref_length_m: float | None = None, case: str | None = None, gamma: float | None = None,
                        cp_max: str | None = None, leeward: str = "zero") -> dict[str, float]:
        """The afterbody's C_S, x_S, xi_S and coefficients at (alpha_S, alpha_N)."""
    def trim(self, *, afterbody: _Afterbody = "newtonian", alpha_range_deg: tuple[float, float] = (0.0, 40.10704565915762),
             mach: float | None = None, cg_m: _ArrayLike | None = None, ref_area_m2: float | None = None,
             ref_length_m: float | None = None, case: str | None = None, gamma: float | None = None,
             cp_max: str | None = None, leeward: str = "zero") -> dict[str, Any] | None:
        """The stable trim under the model nearest alpha 0, or None."""
    def derivatives(self, alpha0_deg: float | None = None, *, at_trim: bool = False, afterbody: _Afterbody = "newtonian",
                    vbar_ratio: float = 1.0, step_deg: float = 0.5, diameter_m: float | None = None,
                    q_Pa: float | None = None, rho_kg_m3: float | None = None, mass_kg: float | None = None,
                    Iy_kg_m2: float | None = None, mach: float | None = None, cg_m: _ArrayLike | None = None,
                    ref_area_m2: float | None = None, ref_length_m: float | None = None, case: str | None = None,
                    gamma: float | None = None, cp_max: str | None = None, leeward: str = "zero") -> dict[str, Any]:
        """The dynamic derivatives, as `capsule derivs --json` (c/V and D/(2V))."""
    def rate_derivatives(self, alpha_deg: float, beta_deg: float = 0.0, *, diameter_m: float | None = None,
                         mach: float | None = None, cg_m: _ArrayLike | None = None, ref_area_m2: float | None = None,
                         ref_length_m: float | None = None, case: str | None = None, gamma: float | None = None,
                         cp_max: str | None = None, leeward: str = "zero") -> dict[str, Any]:
        """Quasi-steady Newtonian pitch-rate derivatives of the whole mesh (_cV and _2VD)."""
    def split_table(self, alpha_S_deg: _ArrayLike, alpha_N_deg: _ArrayLike | None = None, *,
                    afterbody: _Afterbody = "newtonian", mach: float | None = None, cg_m: _ArrayLike | None = None,
                    ref_area_m2: float | None = None, ref_length_m: float | None = None, case: str | None = None,
                    gamma: float | None = None, cp_max: str | None = None, leeward: str = "zero") -> SplitTable:
        """The split-model experiment over a grid of (alpha_S, alpha_N), degrees."""
    def damping_table(self, mach: _ArrayLike, *, afterbody: _Afterbody = "newtonian", vbar_ratio: float = 1.0,
                      step_deg: float = 0.5, diameter_m: float | None = None, cg_m: _ArrayLike | None = None,
                      ref_area_m2: float | None = None, ref_length_m: float | None = None, case: str | None = None,
                      gamma: float | None = None, cp_max: str | None = None, leeward: str = "zero") -> DampingTable:
        """The damping table over Mach numbers (finite, > 1)."""
    def calibrate(self, *, target_trim_deg: float = 14.0, target_ld: float | None = None, turn_deg: float = 25.0,
                  mach: float | None = None, cg_m: _ArrayLike | None = None, ref_area_m2: float | None = None,
                  ref_length_m: float | None = None, case: str | None = None, gamma: float | None = None,
                  cp_max: str | None = None, leeward: str = "zero") -> dict[str, Any]:
        """The reattachment model fitted to a trim angle (and |L/D|), as `capsule calibrate --json`."""
    def tunnel(self, method: Literal["free", "forced"], *, q_Pa: float, spring_Nm_per_rad: float, damping_Nms_per_rad: float,
               T0_K: float = 500.0, T_K: float | None = None, scale: float = 0.1, inertia_kg_m2: float | None = None,
               model_mass_kg: float | None = None, alpha_deg: float | None = None,
               amplitude_deg: float | Sequence[float] = 2.0, frequency_hz: float | None = None,
               sample_rate_hz: float | None = None, noise_deg: float = 0.0, seed: int = 1, runs: int = 1,
               cycles: int = 20, afterbody: _Afterbody = "newtonian", vbar_ratio: float = 1.0,
               flight_q_Pa: float = 20000.0, flight_V_mps: float = 3300.0, flight_Iy_kg_m2: float = 2845.0,
               check_tables: int | None = None, mach: float | None = None, cg_m: _ArrayLike | None = None,
               ref_area_m2: float | None = None, ref_length_m: float | None = None, case: str | None = None,
               gamma: float | None = None, cp_max: str | None = None, leeward: str = "zero") -> TunnelRun:
        """A free- or forced-oscillation campaign, as `capsule tunnel free|forced --json`."""

def parse_afterbody_model(text: str) -> AfterbodyModel:
    """The AfterbodyModel a text names (as --afterbody)."""
def prandtl_meyer_deg(mach: float, gamma: float = 1.4) -> float:
    """The Prandtl-Meyer function nu(M), deg."""
def prandtl_meyer_mach(nu_deg: float, gamma: float = 1.4) -> float:
    """The Mach number whose Prandtl-Meyer angle is nu_deg."""
def cmq_2VD_from_cV(cmq_cV: float, ref_length_m: float, diameter_m: float) -> float:
    """A moment rate derivative from c/V to NASA's D/(2V): x 2 c^2 / D^2."""
def force_rate_2VD_from_cV(x_cV: float, ref_length_m: float, diameter_m: float) -> float:
    """A force rate derivative from c/V to NASA's D/(2V): x 2 c / D."""
def ericsson(dCS_dalphaS: float, dCS_dalphaN: float, xi_S: float, xi_N: float, *, alpha0_deg: float = 0.0,
             CLbar_alpha: float = 0.0, Cmbar_alpha: float = 0.0, vbar_ratio: float = 1.0) -> dict[str, float]:
    """Ericsson's (6.30)-(6.31), corrected."""
def lagged(X_aS: float, X_aN: float, xi_S: float, xi_N: float, vbar_ratio: float = 1.0) -> dict[str, float]:
    """The lumped time lag applied to one afterbody coefficient: alpha, q_cV, alphadot_cV."""
def flight_stability(*, q_Pa: float, rho_kg_m3: float, mass_kg: float, Iy_kg_m2: float, ref_area_m2: float, ref_length_m: float,
                     CL_alpha: float, Cm_alpha: float, Cmq_cV: float, Cmalphadot_cV: float) -> dict[str, Any]:
    """The pitching motion about trim at a flight condition: omega_n, zeta, stability verdicts, a, k1, k2, k3."""
def test_section(mach: float, q_Pa: float, *, gamma: float = 1.4, T0_K: float = 500.0,
                 T_K: float | None = None) -> dict[str, float]:
    """The free stream of a tunnel's test section."""
def flight_reduced_frequency(Cm_alpha: float, *, q_Pa: float, V_mps: float, Iy_kg_m2: float, ref_area_m2: float,
                             ref_length_m: float) -> float:
    """The flight's reduced frequency c omega / V."""
def fit_free_oscillation(theta: _ArrayLike, dt_s: float, t0_s: float = 0.0) -> dict[str, float]:
    """Fits a damped oscillation to a uniformly sampled record."""
def demodulate(x: _ArrayLike, dt_s: float, omega_rad_s: float, *, settle_s: float = 0.0,
               t0_s: float = 0.0) -> dict[str, float]:
    """Synchronous demodulation at omega: amplitude, phase_rad, cycles, window."""
def forced_response(torque: _ArrayLike, theta: _ArrayLike, dt_s: float, omega_rad_s: float, *, settle_s: float = 0.0,
                    t0_s: float = 0.0) -> dict[str, float]:
    """The forced-oscillation measurement (6.36): T/Theta, eta_deg, in_phase, quadrature_over_omega."""
