"""The campaign manifest: a TOML file naming the pump, the channels and the runs of a sweep.

:func:`load_campaign` reads it (issue 13 item 1) and returns a frozen :class:`CampaignInput`
of SI floats and absolute paths; every broken rule is one :class:`gearpump.errors.InputError`
naming the key as the user wrote it (``runs[2].speed``, ``channels.acc.scale``), the value and
the rule. Units are parsed with :func:`gearpump.config.units.parse_quantity`; the signal files
themselves are opened later by :mod:`gearpump.campaign.readers` (only their existence and
their suffix are checked here).
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from gearpump.campaign.readers import SUFFIXES
from gearpump.config.loader import _parse_toml
from gearpump.config.units import parse_quantity
from gearpump.errors import InputError

__all__ = [
    "CHANNEL_KINDS",
    "CHANNEL_UNITS",
    "MIN_RUNS",
    "CampaignInput",
    "ChannelInput",
    "RunInput",
    "campaign_from_dict",
    "load_campaign",
]

#: what a channel measures
CHANNEL_KINDS = ("accelerometer", "hydrophone", "pressure")
#: the SI unit of each kind (the unit of ``scale`` times a file unit)
CHANNEL_UNITS = {"accelerometer": "m/s^2", "hydrophone": "Pa", "pressure": "Pa"}
#: fewest runs of a sweep (a two-segment fit needs at least three points)
MIN_RUNS = 3

_TOP_KEYS = ("campaign", "channels", "runs")
_CAMPAIGN_KEYS = ("name", "pump")
_CHANNEL_KEYS = ("kind", "column", "scale")
_RUN_KEYS = ("file", "speed", "temperature", "inlet_pressure", "outlet_pressure", "flow",
             "sample_rate")
_REQUIRED_RUN_KEYS = _RUN_KEYS[:5]
_CHANNEL_NAME = re.compile(r"[A-Za-z0-9_-]+")
#: "g" alone in an accelerometer scale: pint reads it as the gram; a scale means g_n
_GRAVITY = re.compile(r"(?<![A-Za-z0-9_])g(?![A-Za-z0-9_])")


@dataclass(frozen=True)
class ChannelInput:
    """One measured channel of every run file.

    Attributes
    ----------
    name : str
        The channel's name in the manifest (``[channels.NAME]``).
    kind : str
        One of :data:`CHANNEL_KINDS`.
    column : int
        Index of the channel in each run file [-] (CSV column, WAV/HDF5/TDMS/UFF channel).
    scale : float
        Physical value per file unit [m/s^2 or Pa] (per full scale for a PCM WAV file).
    """

    name: str
    kind: str
    column: int
    scale: float

    @property
    def unit(self) -> str:
        """The SI unit of the scaled signal: ``"m/s^2"`` or ``"Pa"``."""
        return CHANNEL_UNITS[self.kind]


@dataclass(frozen=True)
class RunInput:
    """One run of the sweep: a signal file and its operating point.

    Attributes
    ----------
    index : int
        Position of the run in the manifest [-] (0-based, as in ``runs[i]``).
    file : Path
        The signal file, absolute (a relative path is relative to the manifest's folder).
    speed : float
        Shaft speed [rad/s], > 0.
    temperature : float
        Oil temperature [K], > 0.
    inlet_pressure : float
        Absolute inlet pressure [Pa], > 0.
    outlet_pressure : float
        Absolute outlet pressure [Pa], > inlet pressure.
    flow : float or None
        Measured mean delivery flow [m^3/s], > 0; None when not measured.
    sample_rate : float or None
        Sample rate [Hz], > 0; None when the file carries it.
    """

    index: int
    file: Path
    speed: float
    temperature: float
    inlet_pressure: float
    outlet_pressure: float
    flow: float | None
    sample_rate: float | None


@dataclass(frozen=True)
class CampaignInput:
    """A validated campaign manifest, SI inside.

    Attributes
    ----------
    name : str
        The campaign's name (``campaign.name``; the manifest's stem when absent).
    path : Path
        The manifest file, absolute.
    pump : Path
        The gearpump pump file, absolute; it exists (it is not loaded here).
    channels : tuple of ChannelInput
        In manifest order, at least one.
    runs : tuple of RunInput
        In manifest order, at least :data:`MIN_RUNS`.
    """

    name: str
    path: Path
    pump: Path
    channels: tuple[ChannelInput, ...]
    runs: tuple[RunInput, ...]

    def channel(self, name: str) -> ChannelInput:
        """Return the channel called ``name``.

        Parameters
        ----------
        name : str
            A channel name of the manifest.

        Returns
        -------
        ChannelInput
            The channel.

        Raises
        ------
        InputError
            On key ``channels`` when no channel has that name.
        """
        for channel in self.channels:
            if channel.name == name:
                return channel
        known = ", ".join(c.name for c in self.channels)
        raise InputError("channels", name, f"unknown channel; expected one of {known}")


def _unknown_keys(table: Mapping, allowed: tuple[str, ...], prefix: str) -> None:
    for key in table:
        if key not in allowed:
            raise InputError(f"{prefix}{key}", table[key],
                             f"unknown key; expected one of {', '.join(allowed)}")


def _table(raw: object, key: str, what: str) -> Mapping:
    if not isinstance(raw, Mapping):
        raise InputError(key, raw, f"must be a table ({what})")
    return raw


def _positive(key: str, raw: object, unit: str) -> float:
    value = parse_quantity(key, raw, unit)
    if not value > 0:
        raise InputError(key, raw, "must be greater than zero")
    return value


def _resolve_existing(key: str, raw: object, folder: Path, what: str) -> Path:
    if not isinstance(raw, str) or not raw.strip():
        raise InputError(key, raw, f"must be the path of {what} (a non-empty string)")
    path = (folder / raw).resolve()
    if not path.is_file():
        raise InputError(key, raw, f"no such file: {path}")
    return path


def _channel(name: object, raw: object, taken: dict[int, str]) -> ChannelInput:
    prefix = f"channels.{name}"
    if not isinstance(name, str) or not _CHANNEL_NAME.fullmatch(name):
        raise InputError(prefix, name, "a channel name is letters, digits, '_' and '-'")
    table = _table(raw, prefix, "kind, column, scale")
    _unknown_keys(table, _CHANNEL_KEYS, prefix + ".")
    for key in _CHANNEL_KEYS:
        if key not in table:
            raise InputError(f"{prefix}.{key}", None, "is required")
    kind = table["kind"]
    if kind not in CHANNEL_KINDS:
        raise InputError(f"{prefix}.kind", kind, f"expected one of {', '.join(CHANNEL_KINDS)}")
    column = table["column"]
    if isinstance(column, bool) or not isinstance(column, int) or column < 0:
        raise InputError(f"{prefix}.column", column,
                         "must be a whole number >= 0 (the channel's index in the file)")
    if column in taken:
        raise InputError(f"{prefix}.column", column, f"is already channel '{taken[column]}'")
    taken[column] = name
    scale_raw = table["scale"]
    shown = scale_raw
    if kind == "accelerometer" and isinstance(scale_raw, str):
        shown = _GRAVITY.sub("g_n", scale_raw)  # "1 g" means standard gravity, not a gram
    try:
        scale = parse_quantity(f"{prefix}.scale", shown, CHANNEL_UNITS[kind])
    except InputError as error:
        raise InputError(error.key, scale_raw, error.rule) from None
    if scale == 0:
        raise InputError(f"{prefix}.scale", scale_raw, "must not be zero")
    return ChannelInput(name=name, kind=kind, column=column, scale=scale)


def _run(index: int, raw: object, folder: Path) -> RunInput:
    prefix = f"runs[{index}]"
    table = _table(raw, prefix, "file, speed, temperature, inlet_pressure, outlet_pressure")
    _unknown_keys(table, _RUN_KEYS, prefix + ".")
    for key in _REQUIRED_RUN_KEYS:
        if key not in table:
            raise InputError(f"{prefix}.{key}", None, "is required")
    file = _resolve_existing(f"{prefix}.file", table["file"], folder, "a signal file")
    if file.suffix.lower() not in SUFFIXES:
        raise InputError(f"{prefix}.file", table["file"],
                         f"unknown signal file type; expected one of {', '.join(SUFFIXES)}")
    speed = _positive(f"{prefix}.speed", table["speed"], "rad/s")
    temperature = _positive(f"{prefix}.temperature", table["temperature"], "K")
    inlet = _positive(f"{prefix}.inlet_pressure", table["inlet_pressure"], "Pa")
    outlet = _positive(f"{prefix}.outlet_pressure", table["outlet_pressure"], "Pa")
    if not outlet > inlet:
        raise InputError(f"{prefix}.outlet_pressure", table["outlet_pressure"],
                         f"must exceed the inlet pressure ({table['inlet_pressure']})")
    flow = table.get("flow")
    rate = table.get("sample_rate")
    return RunInput(
        index=index, file=file, speed=speed, temperature=temperature,
        inlet_pressure=inlet, outlet_pressure=outlet,
        flow=None if flow is None else _positive(f"{prefix}.flow", flow, "m^3/s"),
        sample_rate=None if rate is None else _positive(f"{prefix}.sample_rate", rate, "Hz"),
    )


def campaign_from_dict(raw: Mapping, path: Path) -> CampaignInput:
    """Validate a campaign manifest given as nested dicts (as read from TOML).

    Parameters
    ----------
    raw : Mapping
        The manifest's tables: ``campaign``, ``channels``, ``runs``.
    path : Path
        The manifest file; relative paths inside are resolved against its folder.

    Returns
    -------
    CampaignInput
        The validated, frozen campaign.

    Raises
    ------
    InputError
        For the first broken rule, naming its key (``runs[2].speed``).
    """
    path = Path(path).resolve()
    folder = path.parent
    _unknown_keys(raw, _TOP_KEYS, "")
    if "campaign" not in raw:
        raise InputError("campaign", None, "is required: a [campaign] table with name and pump")
    head = _table(raw["campaign"], "campaign", "name, pump")
    _unknown_keys(head, _CAMPAIGN_KEYS, "campaign.")
    name = head.get("name", path.stem)
    if not isinstance(name, str) or not name.strip():
        raise InputError("campaign.name", name, "must be a non-empty string")
    if "pump" not in head:
        raise InputError("campaign.pump", None, "is required: the path of a gearpump pump file")
    pump = _resolve_existing("campaign.pump", head["pump"], folder, "a pump file")

    channels_raw = _table(raw.get("channels"), "channels",
                          "one [channels.NAME] table per channel")
    if not channels_raw:
        raise InputError("channels", {}, "needs at least one [channels.NAME] table")
    taken: dict[int, str] = {}
    channels = tuple(_channel(n, t, taken) for n, t in channels_raw.items())

    runs_raw = raw.get("runs")
    if not isinstance(runs_raw, list) or not all(isinstance(r, Mapping) for r in runs_raw):
        raise InputError("runs", runs_raw, "must be an array of tables ([[runs]])")
    if len(runs_raw) < MIN_RUNS:
        raise InputError("runs", len(runs_raw),
                         f"a sweep needs at least {MIN_RUNS} runs; got {len(runs_raw)}")
    runs = tuple(_run(i, r, folder) for i, r in enumerate(runs_raw))
    return CampaignInput(name=name.strip(), path=path, pump=pump, channels=channels, runs=runs)


def load_campaign(path: str | Path) -> CampaignInput:
    """Read and validate a campaign manifest (TOML with units, issue 13 item 1).

    Parameters
    ----------
    path : str or Path
        The manifest file.

    Returns
    -------
    CampaignInput
        The validated, frozen campaign (SI values, absolute paths).

    Raises
    ------
    InputError
        On the manifest's file name when it cannot be read or is not valid TOML, else on the
        key of the first broken rule.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        reason = getattr(error, "strerror", None) or str(error)
        raise InputError(path.name, str(path), f"cannot be read: {reason}") from None
    raw = _parse_toml(text, path.name, str(path))
    return campaign_from_dict(raw, path)
