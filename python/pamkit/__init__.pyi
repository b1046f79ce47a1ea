"""Typed stubs of pamkit (the Rust module pamkit._native and the fit wrapper)."""

from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = Union[npt.NDArray[np.float64], Sequence[float]]

class PamkitError(ValueError):
    """A bad input or a failed run (the message is the command line's)."""

def rigs() -> List[str]:
    """The built-in rigs' names (as `pamkit rigs`)."""

def rig(name: str) -> Dict[str, Any]:
    """The rig's parameters, the JSON object of `pamkit rig show NAME`, and the names of a
    Python controller's vectors: "measurement", "reference", "input" (lists of str)."""

def simulate(
    rig: str,
    input: Union[str, npt.NDArray[np.float64], None] = ...,
    duration_s: Optional[float] = ...,
    sample_time_s: float = ...,
    rig_params: Optional[Mapping[str, Any]] = ...,
) -> Dict[str, npt.NDArray[np.float64]]:
    """Open loop: `input` is "step" (default), "sine", "chirp" or an array (samples, inputs),
    row k held from k * sample_time_s; returns the log's columns (t_s, x_m, ...)."""

Controller = Callable[[float, npt.NDArray[np.float64], npt.NDArray[np.float64]], ArrayLike]

def run(
    rig: str,
    scenario: str,
    controller: Union[str, Controller],
    duration_s: Optional[float] = ...,
    faults: Optional[Sequence[str]] = ...,
    rig_params: Optional[Mapping[str, Any]] = ...,
    sample_time_s: float = ...,
    tuned: Optional[Mapping[str, Any]] = ...,
    plant_params: Optional[Mapping[str, Any]] = ...,
) -> Tuple[Dict[str, Any], Dict[str, npt.NDArray[np.float64]]]:
    """A scenario run: (summary as summary.json, log columns), as `pamkit sim --scenario`.
    `controller` is a built-in name or a callable (t_s, measurement, reference) -> input
    called once per sample; an exception in it is re-raised with the log so far as `.log`.
    `tuned` is a tuned file (`tune(...)`'s dict, or {"controller", "parameters"}), as
    `pamkit sim --tuned F`; `plant_params` a plant apart from `rig_params` (the controller's
    model), as `pamkit sim --plant-file F`."""

def tune(
    scenario: str,
    controller: str,
    budget: int = ...,
    seed: int = ...,
    samples: int = ...,
    spreads: Optional[Sequence[str]] = ...,
    objective: str = ...,
    bounds: Optional[Mapping[str, Tuple[float, float]]] = ...,
    threads: Optional[int] = ...,
    duration_s: Optional[float] = ...,
    sample_time_s: Optional[float] = ...,
    rig_params: Optional[Mapping[str, Any]] = ...,
) -> Dict[str, Any]:
    """Tunes a controller's declared tunables on a scenario: the tuned file of
    `pamkit tune --scenario S --controller C --out F` as a dict."""

def tunables(rig: str, controller: str) -> List[Dict[str, Any]]:
    """The declared tunables of a controller, as `pamkit tune --list` prints them."""

def compare(
    scenario: str,
    duration_s: Optional[float] = ...,
    sample_time_s: Optional[float] = ...,
    rig_params: Optional[Mapping[str, Any]] = ...,
) -> Dict[str, Any]:
    """Every controller of the scenario's rig: {"scenario", "rows": [{"controller",
    "metrics"}]}, as `pamkit compare --scenario S --json F`."""

def fit(
    kind: str,
    data: Mapping[str, Any],
    validate: Optional[Mapping[str, Any]] = ...,
    **options: Any,
) -> Tuple[Dict[str, Any], Dict[str, Any]]:
    """A fit of `kind` to the columns of `data`: (model JSON, fit report JSON)."""

def synth_hjb(system: Mapping[str, Any], degree: int) -> Law:
    """The Lukes power-series HJB law of `system` (the `--system` JSON of `pamkit synth hjb`)."""

class Law:
    """A feedback law u = feedback(x) with its value function V = value(x)."""

    nstates: int
    ninputs: int
    degree: int
    def eval(self, x: ArrayLike) -> Tuple[npt.NDArray[np.float64], float]:
        """(u, V) at the state x."""
    def to_json(self) -> Dict[str, Any]:
        """The law JSON object ({"degree", "feedback", "value"})."""
    @staticmethod
    def from_json(law: Mapping[str, Any]) -> Law:
        """A law from its JSON object."""

class DynamicHysteresis:
    """A fitted dynamic-hysteresis model stepped sample by sample (the fit's units)."""

    def __init__(self, model: Mapping[str, Any], input0: float) -> None: ...
    def reset(self, input0: float) -> None:
        """Back at rest at the input input0."""
    def output_at(self, input: float) -> float:
        """The output if input is applied at the next sample (state kept)."""
    def advance(self, input: float) -> float:
        """Applies input for one sample; returns the output."""
    def inverse(self, desired: float, input_min: float, input_max: float) -> Tuple[float, float, bool]:
        """(input, output, exact): the input for the desired output at the next sample."""
    def simulate(self, input: ArrayLike) -> npt.NDArray[np.float64]:
        """The free-run output of an input series, from rest."""

class Nmpc:
    """The seed 001 outer-loop NMPC of the linear axis (SI units: m, m/s, Pa)."""

    sample_time_s: float
    def __init__(
        self,
        settings: Optional[Mapping[str, Any]] = ...,
        x0_m: Optional[float] = ...,
        p_mean_pa: Optional[float] = ...,
    ) -> None: ...
    def step(self, state: ArrayLike, target: ArrayLike) -> npt.NDArray[np.float64]:
        """Pressures [p_l_pa, p_r_pa] to apply now, from state [x_m, v_mps] and target
        [x_end_m, v_end_mps, p_mean_now_pa, p_l_tail_pa, p_r_tail_pa]."""
    def target(
        self, x_m: float, v_mps: float, a_mps2: float, p_mean_pa: float, p_mean_now_pa: float
    ) -> npt.NDArray[np.float64]:
        """The target for a reference point at the end of the horizon (inverse model)."""
    def target_at(self, t_s: float) -> npt.NDArray[np.float64]:
        """The target at t_s along the seed 001 experiment (as `pamkit bench nmpc`)."""
    def advance(self, state: ArrayLike, pressures_pa: ArrayLike) -> npt.NDArray[np.float64]:
        """The carriage state one 5 ms sample later (the NMPC's model, RK4)."""
    def timing(self) -> Dict[str, float]:
        """median_us, p99_us, max_us (and min, mean, samples) of the Rust solves so far."""
    def last_info(self) -> Optional[Dict[str, Any]]:
        """Status, iterations, errors of the last solve."""
    def settings(self) -> Dict[str, Any]:
        """The settings (as `pamkit bench nmpc --print-settings`)."""

def experiment(
    kind: str,
    rig_params: Optional[Mapping[str, Any]] = ...,
    duration_s: float = ...,
    sample_time_s: float = ...,
    differential_bar: float = ...,
    dither_v: float = ...,
    seed: int = ...,
    plan: bool = ...,
) -> Any:
    """An identification experiment (`static` or `dynamic`) on the linear axis `rig_params`
    (the true plant): the log's columns as `pamkit experiment --kind --log` writes them; with
    `plan=True` (dynamic) the tuple (log, plan)."""

def fit_rig(
    dynamic: Union[Mapping[str, Any], Sequence[Mapping[str, Any]]],
    static_log: Optional[Mapping[str, Any]] = ...,
    mass_kg: Optional[float] = ...,
    rig_params: Optional[Mapping[str, Any]] = ...,
    validation_fraction: float = ...,
    allow_uncertain: bool = ...,
) -> Tuple[Dict[str, Any], Dict[str, Any]]:
    """The whole-rig fit of `pamkit fit rig`: (identified rig parameters, report)."""

def merge(
    rig: str, model: Mapping[str, Any], rig_params: Optional[Mapping[str, Any]] = ...
) -> Dict[str, Any]:
    """The rig's parameters with a fitted model written in (as `pamkit fit merge`)."""
