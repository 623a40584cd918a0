"""Type hints of wheeltrack (docs/python.md). Units: SI unless a key's unit says otherwise (the
case file's: km/h for vehicle.speed_kmh, ...; docs/config-reference.md)."""

import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]

class InputError(ValueError):
    """Bad user input: the one-line message of the CLI (which exits 2 for it)."""

class SimulationError(RuntimeError):
    """A run that started from valid input but could not finish (the CLI exits 4)."""

class Case:
    """A simulation case: every key of the case file, with its unit, default and range."""

    @staticmethod
    def load(path: Union[str, os.PathLike]) -> Case:
        """Loads and validates a case file (TOML). Raises InputError with the CLI's message."""
    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> Case:
        """A case from a dict shaped like the case file; omitted keys take their defaults."""
    def set(self, key: str, value: Union[float, int, bool, str, Sequence[Any]]) -> None:
        """Sets one key as --set KEY=VALUE does (same paths, units, ranges, messages); the
        case is unchanged when InputError is raised."""
    def get(self, key: str) -> Any:
        """The resolved value of one key, in the case file's unit."""
    def to_dict(self) -> Dict[str, Any]:
        """The resolved case (every key), as case.resolved.toml holds it."""
    def to_toml(self) -> str:
        """The resolved case as TOML text (case.resolved.toml)."""
    def copy(self) -> Case:
        """An independent copy."""
    @property
    def name(self) -> str:
        """The case's name (key 'name')."""
    @property
    def source(self) -> str:
        """The file the case was loaded from, or '<dict>'."""
    @property
    def overrides(self) -> List[str]:
        """The set() calls applied, as --set KEY=VALUE texts."""

class Result:
    """A finished run. Arrays are read-only float64 views of the C++ buffers (no copy)."""

    @property
    def time(self) -> FloatArray:
        """Output times (s): every output.every-th step."""
    @property
    def channels(self) -> Dict[str, FloatArray]:
        """Channel id (e.g. 'rail_accel:node=71', 'contact_force') -> values over `time`, in
        `units[id]`."""
    @property
    def units(self) -> Dict[str, str]:
        """Channel id -> unit ('m', 'm/s', 'm/s^2', 'N', ...)."""
    @property
    def labels(self) -> Dict[str, str]:
        """Channel id -> CSV column name in the run folder."""
    @property
    def summary(self) -> Dict[str, Any]:
        """summary.json's content (the same keys and numbers): peaks (N, g, s), events (s)."""
    @property
    def summary_json(self) -> str:
        """summary.json's text."""
    @property
    def contact_force(self) -> Tuple[FloatArray, FloatArray]:
        """(step_time [s], step_force [N]) at every time step (full rate)."""
    @property
    def case_name(self) -> str:
        """The name of the case that ran."""
    def save(self, folder: Union[str, os.PathLike], overwrite: bool = False) -> str:
        """Writes the run folder as `wheeltrack simulate --out folder` does, staged (complete or
        absent). Returns the folder."""

class Fit:
    """A calibration's outcome, as `wheeltrack calibrate` writes it."""

    summary: Dict[str, Any]
    """calibration.json as a dict."""
    exit_code: int
    """calibrate's exit code: 0 success, 4 not converged, 5 the fit does not describe the data."""
    parameter_names: List[str]
    """The free parameters (case keys, '<column>.offset', '<column>.gain') in the spec's order."""
    values: Dict[str, float]
    """Fitted values in the parameters' units (case keys: the case file's; offsets: s)."""
    standard_errors: Dict[str, float]
    """Standard errors, same units (NaN when the Jacobian could not be used)."""
    correlation: FloatArray
    """Correlation matrix (parameter order), 2-D."""
    success: bool
    """Converged and the fit describes the data (calibrate's exit 0)."""
    warnings: List[str]
    """The analysis' warnings."""
    s2: float
    """Residual variance factor 2 cost / (m - n) (1 when the noise sd is right)."""
    evaluations: Dict[str, Any]
    """The evaluation log at full precision: 'parameters' (evaluations x parameters, physical
    units), 'cost' (0.5 |r|^2, NaN if failed), 'wall_s' (s), 'purpose' and 'status' (lists of
    str)."""
    folder: Optional[str]
    """The folder written (calibrate's out=), else None."""

def simulate(case: Case, channels: Optional[Sequence[str]] = None,
             solver: Optional[str] = None) -> Result:
    """Runs the case; channels: ids (None: the case's [output]); solver: None, 'direct' or
    'modal'. Releases the GIL; KeyboardInterrupt on Ctrl-C."""

def receptance(case: Case, excite: str, respond: Union[str, Sequence[str], None] = None,
               frequencies_hz: Optional[Sequence[float]] = None, from_hz: float = 10.0,
               to_hz: float = 5000.0, points: int = 400, spacing: str = "log",
               quantity: str = "receptance", threads: int = 0) -> Dict[str, Any]:
    """The track's FRF: {'frequency_hz' (Hz), 'responses': {point: complex array (m/N for a
    receptance)}, 'excite', 'quantity', 'unit'}."""

def synth(case: Case, channels: Mapping[str, str], rate_hz: float = 25600.0,
          noise_fraction: float = 0.0, offset_s: float = 0.0, seed: int = 1,
          out: Optional[str] = None, noise: float = 0.0,
          overwrite: bool = False) -> Dict[str, FloatArray]:
    """A synthetic trace as `wheeltrack synth` makes it: {'time' (s), NAME: values at full
    precision, 'units': {NAME: unit}}; rate_hz (Hz), offset_s (s), noise (channel unit) or
    noise_fraction (of the RMS); out: also write the CSV (None: no file)."""

def calibrate(spec: Union[str, os.PathLike, Mapping[str, Any]],
              set: Optional[Sequence[str]] = None, out: Optional[str] = None,
              overwrite: bool = False) -> Fit:
    """Fits a calibration spec (file or dict) as `wheeltrack calibrate` does."""

def report(folder: str, out: str = "") -> str:
    """Writes the HTML report of a run folder (default FOLDER/report.html); returns the file."""
