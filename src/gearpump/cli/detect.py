"""``gearpump cavitation detect CAMPAIGN.toml [--reference REF.toml] [--band 20:45kHz]
[--plot DIR] [--out result.nc] [--json]`` and ``gearpump cavitation synth OUTDIR --onset
3200rpm ...`` (issue 13): cavitation detection from measurements over a speed sweep, and a
synthetic campaign to try it on."""

from __future__ import annotations

import contextlib
import math

from gearpump.cli.common import check_output_path, max_time, print_json_with_files, show_progress
from gearpump.errors import InputError
from gearpump.parallel import all_cores

#: format of --band
_BAND_FORM = 'needs LOW:HIGH with a unit, e.g. "20:45kHz" or "20000:45000Hz"'


def _quantity(flag: str, text: str, unit: str, example: str) -> float:
    from gearpump.config.units import parse_quantity

    value = parse_quantity(flag, text.strip(), unit)
    if not (math.isfinite(value) and value > 0):
        raise InputError(flag, text, f"must be a finite value > 0, e.g. \"{example}\"")
    return value


def parse_band(text: str) -> tuple[float, float]:
    """``LOW:HIGH`` with a unit on the last (or both) values, e.g. ``20:45kHz`` [Hz]."""
    parts = [s.strip() for s in text.split(":")]
    if len(parts) != 2 or not all(parts):
        raise InputError("--band", text, _BAND_FORM)
    last = parts[1]
    end = 0
    while end < len(last) and (last[end].isdigit() or last[end] in ".eE+-"):
        end += 1
    unit = last[end:].strip()
    if not unit:
        raise InputError("--band", text, _BAND_FORM)
    try:
        float(parts[0])
        parts[0] = f"{parts[0]} {unit}"
    except ValueError:
        pass
    low, high = (_quantity("--band", p, "Hz", "20:45kHz") for p in parts)
    if not low < high:
        raise InputError("--band", text, "needs LOW < HIGH")
    return low, high


def register(subparsers):
    group = subparsers.add_parser(
        "cavitation", help="cavitation from measurements: detect (a campaign), synth (a "
                           "synthetic campaign)")
    sub = group.add_subparsers(dest="cavitation_command", metavar="ACTION",
                               parser_class=type(group))
    d = sub.add_parser("detect", help="onset of cavitation of every channel of a measured "
                                      "speed sweep, and its lead over the efficiency drop")
    d.add_argument("campaign", help="campaign manifest (TOML, units on every value)")
    d.add_argument("--reference", metavar="REF.toml",
                   help="reference campaign (e.g. the prototype built not to cavitate): the "
                        "intensity index is the band-RMS ratio to it at each speed")
    d.add_argument("--band", metavar="[CHANNEL=]LOW:HIGH", action="append", default=[],
                   help='detection band of every channel, e.g. "20:45kHz", or of one channel, '
                        'e.g. "p_out=0.5:10kHz" (repeatable; default: chosen per channel from '
                        'the data)')
    d.add_argument("--model", choices=("auto", "on", "off"), default="auto",
                   help="LP cavitation model beside the measurement (auto: when the pump file "
                        "names a cavitation model)")
    d.add_argument("--workers", type=int, default=None, metavar="N",
                   help="processes over the runs (default: all cores)")
    d.add_argument("--plot", metavar="DIR", help="write the figures (PNG) into this folder")
    d.add_argument("--out", metavar="FILE.nc", help="save the result as NetCDF (or .json)")
    d.add_argument("--json", action="store_true", help="machine-readable output (SI keys)")
    d.set_defaults(run=run_detect)
    s = sub.add_parser("synth", help="write a synthetic campaign (every file format) with a "
                                     "known cavitation onset")
    s.add_argument("outdir", help="folder to write the campaign into")
    s.add_argument("--onset", default="3200rpm", help="inception speed at the first "
                   "temperature, e.g. 3200rpm (default)")
    s.add_argument("--pump", default=None, metavar="PUMP.toml",
                   help="pump file (default: the shipped examples/ch3_table6.toml)")
    s.add_argument("--speeds", default="1000:6000:21", metavar="START:STOP:COUNT",
                   help="speeds in rpm (default 1000:6000:21)")
    s.add_argument("--temperatures", default="40,80degC", metavar="T1,T2,...UNIT",
                   help='oil temperatures (default "40,80degC")')
    s.add_argument("--inlet-pressure", default="1bar", help="absolute (default 1bar)")
    s.add_argument("--outlet-pressure", default="21bar", help="absolute (default 21bar)")
    s.add_argument("--duration", default="2s", help="per run (default 2s)")
    s.add_argument("--sample-rate", default="100kHz", help="(default 100kHz)")
    s.add_argument("--noise", type=float, default=0.05,
                   help="sensor noise as a fraction of each channel's floor (default 0.05)")
    s.add_argument("--formats", default="wav", metavar="F1,F2",
                   help="any of wav,csv,h5,tdms,uff (default wav)")
    s.add_argument("--no-cavitation", action="store_true",
                   help="the prototype built not to cavitate")
    s.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    s.add_argument("--workers", type=int, default=None, metavar="N",
                   help="processes over the runs (default: all cores)")
    s.add_argument("--json", action="store_true", help="machine-readable output (SI keys)")
    s.set_defaults(run=run_synth)
    for p in (d, s):
        p.add_argument("--max-time", type=max_time, default=None, metavar="SECONDS",
                       help="stop with a refusal (exit 2) instead of running longer than this "
                            "wall time (default: no limit)")
    group.set_defaults(run=None)


@contextlib.contextmanager
def _flags(names: dict):
    """Show a refusal of the study under the flag the user typed (the core names fields)."""
    try:
        yield
    except InputError as exc:
        if exc.key not in names:
            raise
        raise type(exc)(names[exc.key], exc.value, exc.rule) from None


def _workers(value) -> int:
    if value is None:
        return all_cores()
    if not 1 <= value <= 256:
        raise InputError("--workers", value, "must lie in [1, 256]")
    return value


def run_detect(args) -> int:
    from gearpump.api import detect_cavitation
    from gearpump.studies.detection import DetectionSettings

    if args.out:
        check_output_path("--out", args.out)
    band, per_channel = None, []
    for text in args.band:
        name, sep, rest = text.partition("=")
        if sep:
            if not name.strip():
                raise InputError("--band", text, 'needs a channel name before "=", e.g. '
                                 '"p_out=0.5:10kHz"')
            per_channel.append((name.strip(), parse_band(rest)))
        elif band is None:
            band = parse_band(text)
        else:
            raise InputError("--band", text, "gives a second band for every channel; name "
                             'the channel, e.g. "p_out=0.5:10kHz"')
    with _flags({"band_hz": "--band", "reference": "--reference"}):
        result = detect_cavitation(args.campaign, reference=args.reference,
                                   settings=DetectionSettings(band=band,
                                                              channel_bands=tuple(per_channel)),
                                   workers=_workers(args.workers), model=args.model,
                                   progress=show_progress() and not args.json)
    s = result.summary()
    written = []
    if args.out:
        written.append(result.save(args.out))
    if args.plot:
        written.extend(result.plot_files(args.plot))
    if args.json:
        return print_json_with_files(s, written)
    drop = s["efficiency_drop_speed_rpm"]
    print(f"{s['campaign']}: {s['runs']} runs, {len(s['channels'])} channels, "
          f"{len(s['temperatures_k'])} temperature group(s), {s['wall_time_s']:.1f} s")
    print(f"  efficiency drop (1 %): {'none' if drop is None else f'{drop:.0f} rpm'}")
    print("  channel       band [kHz]      onset [rpm]   95 % interval    sigma    lead [rpm]")
    for ch in s["channels"]:
        lo, hi = s["band_hz"][ch]
        onset = s["onset_speed_rpm"][ch]
        ci = s["onset_confidence_rpm"][ch]
        sig = s["onset_cavitation_number"][ch]
        lead = s["lead_rpm"][ch]
        print(f"  {ch:<10} {lo / 1e3:6.1f}-{hi / 1e3:<6.1f}  "
              f"{'none' if onset is None else f'{onset:.0f}':>12}   "
              f"{'' if ci is None else f'{ci[0]:.0f}-{ci[1]:.0f}':>14}  "
              f"{'' if sig is None else f'{sig:.3g}':>7}  {'' if lead is None else f'{lead:.0f}':>10}")
    for path in written:
        print(f"  wrote {path}")
    return 0


def run_synth(args) -> int:
    from importlib.resources import files

    from gearpump.api import synthesize_campaign
    from gearpump.cli.cavitation import parse_values
    from gearpump.cli.dynamics import parse_speeds

    speeds = parse_speeds(args.speeds) * math.pi / 30
    temps = parse_values("--temperatures", args.temperatures, "K", "40,80degC")
    onset = _quantity("--onset", args.onset, "rad/s", "3200rpm")
    p_in = _quantity("--inlet-pressure", args.inlet_pressure, "Pa", "1bar")
    p_out = _quantity("--outlet-pressure", args.outlet_pressure, "Pa", "21bar")
    if p_out <= p_in:
        raise InputError("--outlet-pressure", args.outlet_pressure,
                         "must exceed the inlet pressure")
    duration = _quantity("--duration", args.duration, "s", "2s")
    rate = _quantity("--sample-rate", args.sample_rate, "Hz", "100kHz")
    if not (0.05 <= duration <= 600):
        raise InputError("--duration", args.duration, "must lie in [0.05, 600] s")
    if not (1e3 <= rate <= 1e6):
        raise InputError("--sample-rate", args.sample_rate, "must lie in [1, 1000] kHz")
    if not (math.isfinite(args.noise) and 0.0 <= args.noise <= 10.0):
        raise InputError("--noise", args.noise, "must lie in [0, 10]")
    formats = tuple(f.strip() for f in args.formats.split(",") if f.strip())
    pump = args.pump or str(files("gearpump.data").joinpath("examples/ch3_table6.toml"))
    with _flags({"formats": "--formats"}):
        truth = synthesize_campaign(args.outdir, pump_path=pump, onset_speed=onset, speeds=speeds,
                                    temperatures=temps, inlet_pressure=p_in, outlet_pressure=p_out,
                                    duration=duration, sample_rate=rate, noise=args.noise,
                                    cavitating=not args.no_cavitation, seed=args.seed,
                                    formats=formats, workers=_workers(args.workers),
                                    progress=show_progress() and not args.json)
    if args.json:
        return print_json_with_files(truth, truth["manifests"])
    print(f"wrote {truth['runs']} runs in {len(truth['manifests'])} format(s) in "
          f"{truth['wall_time_s']:.1f} s")
    for t, n in zip(truth["temperatures_k"], truth["inception_speed_rpm"]):
        shown = "none" if n is None else f"{n:.0f} rpm"
        print(f"  {t - 273.15:.0f} degC: inception at {shown}")
    for m in truth["manifests"]:
        print(f"  {m}")
    return 0

