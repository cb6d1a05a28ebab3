"""capsule.studies: the database and the what-if runs from a case (docs/database.md, docs/whatif.md)."""
import os
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from capsule._results import Results
from capsule.aero import AeroTable

_CaseLike = str | os.PathLike[str] | dict[str, Any] | Case

class Case:
    """A case as the program's reader read it (capsule.studies.read_case)."""
    @property
    def job(self) -> Literal["whatif", "database"]: """'whatif' or 'database': the sections read."""
    @property
    def file(self) -> str: """The case file, or the name a text was read as ("<text>", "<dict>")."""
    @property
    def path(self) -> str | None: """The case file's path; None for a text or a dict."""
    @property
    def text(self) -> str | None: """The TOML text read (a dict's as to_toml wrote it); None for a file."""
    @property
    def name(self) -> str: """The database's name or the what-if's title."""
    @property
    def description(self) -> str: """A database's description."""
    @property
    def preset(self) -> str | None: """The named case ('gemini') or None."""
    @property
    def body(self) -> dict[str, Any] | None: """shape, mesh, parameters, segments, max_edge_m; None without [body]."""
    @property
    def mach(self) -> npt.NDArray[np.float64]: """The Mach numbers as read (a database's, sorted; a what-if's one)."""
    @property
    def alpha_deg(self) -> npt.NDArray[np.float64]: """A database's angles of attack, deg."""
    @property
    def beta_deg(self) -> npt.NDArray[np.float64]: """A database's sideslip angles, deg."""
    @property
    def cg_m(self) -> npt.NDArray[np.float64]: """The CGs, (n, 3), body axes, m."""
    @property
    def ref_area_m2(self) -> float: """The reference area, m^2."""
    @property
    def ref_length_m(self) -> float: """The reference length, m."""
    @property
    def gamma(self) -> float: """The ratio of specific heats."""
    @property
    def cp_max(self) -> str: """The Cp_max law as given."""
    @property
    def shadow(self) -> str: """The shadow law as given."""
    @property
    def leeward(self) -> str: """The leeward law as given."""
    @property
    def afterbody(self) -> str: """The afterbody's separated-flow model as given."""
    @property
    def damping(self) -> bool | None: """laws.damping / [damping] enabled; None if not given."""
    @property
    def sweep(self) -> dict[str, npt.NDArray[np.float64]]: """A what-if's swept axes: key -> values."""
    @property
    def num_points(self) -> int: """A what-if's points (0 without [body])."""
    @property
    def has_deorbit(self) -> bool: """A what-if with [deorbit]."""

class WhatIf:
    """A what-if run (capsule.studies.run_whatif)."""
    @property
    def case(self) -> Case: """The Case run."""
    @property
    def points(self) -> Results | None: """One value per point, whatif.csv's columns, flat in its order; None without [body]."""
    @property
    def curves(self) -> Results | None: """(points, alpha): point, alpha_deg, Cm; None without curves."""
    @property
    def deorbit(self) -> Results | None: """Per (dV, phi), whatif_deorbit.csv's columns; None without [deorbit]."""
    @property
    def axes(self) -> list[dict[str, Any]]: """The swept axes: key, kind, parameter, values, trim_slope_deg_per_unit."""
    @property
    def shape(self) -> tuple[int, ...]: """The grid's shape (one entry per axis; the last varies fastest)."""
    @property
    def meshes_built(self) -> int: """Meshes built (one per shape point)."""
    @property
    def triangles(self) -> list[int]: """Triangles per mesh built."""
    @property
    def attitudes_evaluated(self) -> int: """Attitudes whose geometry was computed."""
    @property
    def elapsed_s(self) -> float: """The computation's wall time, s."""
    @property
    def json(self) -> dict[str, Any] | None: """whatif.json's contents when written (output=), else None."""
    @property
    def outputs(self) -> list[str]: """The files written, whatif.json last (empty without output=)."""
    @property
    def output_dir(self) -> str | None: """The folder written, or None."""
    def trim_slope(self, axis: int | str) -> float:
        """The pooled trim slope along an axis (index or key), deg per unit of the axis."""

class Database:
    """An aerodynamic database (capsule.studies.run_database)."""
    @property
    def case(self) -> Case: """The Case run."""
    @property
    def rows(self) -> Results | None: """Shape (alpha, beta, mach, cg): database.csv's columns, parts under .parts; None if incomplete."""
    @property
    def per_mach(self) -> Results | None: """Shape (cg, mach): per_mach.csv's columns; None if incomplete."""
    @property
    def tables(self) -> list[AeroTable]: """One aero table per CG (aero_table_cg<i>.csv)."""
    @property
    def damping_missing(self) -> list[dict[str, Any]]: """The CGs without a damping table: cg_index, reason."""
    @property
    def complete(self) -> bool: """False for a shard or a run stopped by max_chunks."""
    @property
    def summary(self) -> dict[str, Any] | None: """The program's --json summary when a folder was written."""
    @property
    def files(self) -> list[str]: """The files written (empty without output=)."""
    @property
    def output_dir(self) -> str | None: """The folder written, or None."""

def read_case(case: _CaseLike, job: Literal["whatif", "database"] = "whatif", *, folder: str | None = None,
              name: str | None = None) -> Case:
    """Reads a case (a path, TOML text, or a dict of the file's keys) with the program's reader."""

def run_whatif(case: _CaseLike, *, output: str | None = None, plots: bool = True, folder: str | None = None,
               name: str | None = None) -> WhatIf:
    """Runs a what-if case (`capsule whatif`), in memory unless output= names a folder."""

def run_database(case: _CaseLike, *, output: str | None = None, resume: bool = False, shard: str | None = None,
                 max_chunks: int | None = None, folder: str | None = None, name: str | None = None) -> Database:
    """Computes an aerodynamic database (`capsule database`), in memory unless output= names a folder."""

def to_toml(case: dict[str, Any]) -> str:
    """The TOML text of a case given as a dict with the case file's keys."""
