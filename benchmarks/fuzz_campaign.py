"""Developer run of the CLI fuzz campaign (issue 9, item 1): many more draws than CI.

Draws command lines with the strategies of ``tests/fuzz/strategies.py``, runs each one
in-process with ``--max-time`` and classifies how it ended (``tests/fuzz/harness.py``):
ok-result, refusal, internal error, wrong result, messy refusal, hang. Prints the class
table per subcommand, then every failure grouped by (subcommand, class, reason) with one
reproduction command each (the shortest).

Run (from the repository root, one process; the LP cache goes to $GEARPUMP_CACHE or a
fresh temporary folder):

    PYTHONPATH=src python benchmarks/fuzz_campaign.py --examples 50
    PYTHONPATH=src python benchmarks/fuzz_campaign.py --examples 200 --commands check,geometry --seed 7

``--seed`` picks another deterministic sample (the CI test uses the derandomized one).
"""

from __future__ import annotations

import argparse
import collections
import os
import re
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
os.chdir(ROOT)

from hypothesis import HealthCheck, Phase, given, seed, settings  # noqa: E402

from fuzz import strategies  # noqa: E402
from fuzz.harness import CLASSES, blames, run_case  # noqa: E402
from fuzz.strategies import ISSUE_9_CASES, PUMP_COMMANDS, any_case  # noqa: E402

COMMANDS = (*PUMP_COMMANDS, "bearing")


def campaign(command: str, examples: int, scratch: str, random_seed: int | None,
             long_lists: bool):
    """Outcomes of ``examples`` drawn runs of ``command``."""
    outcomes = []

    @settings(max_examples=examples, deadline=None, database=None, phases=[Phase.generate],
              derandomize=random_seed is None,
              suppress_health_check=list(HealthCheck))
    @given(case=any_case(command, scratch, long_lists))
    def draw(case):
        outcome = run_case(case)
        outcomes.append((case, outcome))
        mark = "." if not outcome.failed else outcome.kind[0].upper()
        print(mark, end="", flush=True)

    if random_seed is not None:
        draw = seed(random_seed)(draw)
    draw()
    print()
    return outcomes


#: overrides the minimiser keeps: they bound the cost of the run, or set the operating point
#: that the result is checked against (``Case.asked``)
_COST_KEYS = ("kinematics.angular_step=", "lp.axial_slices=", "operating.outlet_pressure=",
              "operating.inlet_pressure=")


def minimise(case, outcome):
    """Drop ``--set`` overrides one at a time while the run still fails the same way
    (same class and reason signature); the shortest such case and its outcome."""
    import dataclasses

    key = (outcome.kind, signature(outcome))
    i = 0
    while i < len(case.argv):
        if case.argv[i] != "--set" or case.argv[i + 1].startswith(_COST_KEYS):
            i += 1
            continue
        trial = dataclasses.replace(case, argv=case.argv[:i] + case.argv[i + 2:])
        result = run_case(trial)
        if (result.kind, signature(result)) == key:
            case, outcome = trial, result
        else:
            i += 2
    return case, outcome


def signature(outcome) -> str:
    """The reason with its numbers and quoted values blanked, to group alike failures."""
    text = re.sub(r'"[^"]*"|\'[^\']*\'', '"…"', outcome.reason)
    text = re.sub(r"[-+]?\d[\d.eE+-]*", "#", text)
    return text[:120]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--examples", type=int, default=30, help="draws per subcommand")
    parser.add_argument("--commands", default=",".join(COMMANDS),
                        help=f"comma-separated subset of {','.join(COMMANDS)}")
    parser.add_argument("--seed", type=int, default=None,
                        help="random seed (default: the derandomized CI sample)")
    parser.add_argument("--no-long-lists", action="store_true",
                        help="cap list lengths at 300 items (default: up to 100 000)")
    parser.add_argument("--refusals", action="store_true",
                        help="also list the refusals, grouped by (subcommand, family, reason)")
    parser.add_argument("--lp-step", default=None,
                        help='angular step of the LP draws, e.g. "0.5 deg" (default: the CI\'s '
                             'coarsest step, 2 deg)')
    parser.add_argument("--minimise", action="store_true",
                        help="shorten each failure group's reproduction by dropping --set "
                             "overrides that it does not need (reruns the case)")
    parser.add_argument("--issue-cases", action="store_true",
                        help="also run the reproductions listed in issue 9")
    args = parser.parse_args(argv)
    if args.lp_step:
        strategies.COARSE_STEP = f'"{args.lp_step}"'
    os.environ.setdefault("GEARPUMP_CACHE", tempfile.mkdtemp(prefix="gpcache-fuzz-"))
    scratch = tempfile.mkdtemp(prefix="gearpump-fuzz-files-")
    table, failures, runs, slowest = {}, collections.defaultdict(list), 0, {}
    refusals, elsewhere = collections.Counter(), collections.defaultdict(list)
    start = time.monotonic()
    for command in args.commands.split(","):
        print(f"{command}: ", end="", flush=True)
        outcomes = [(case, run_case(case)) for case in ISSUE_9_CASES[command]] if args.issue_cases else []
        outcomes += campaign(command, args.examples, scratch, args.seed, not args.no_long_lists)
        runs += len(outcomes)
        table[command] = collections.Counter(o.kind for _, o in outcomes)
        slowest[command] = max((o for _, o in outcomes), key=lambda o: o.wall)
        for case, outcome in outcomes:
            if outcome.failed:
                failures[(command, outcome.kind, signature(outcome))].append((case, outcome))
            elif outcome.kind == "refusal":
                refusals[(command, case.family, signature(outcome))] += 1
                blamed = blames(outcome)
                if case.fault and blamed and not blamed.startswith(case.fault) \
                        and not case.fault.startswith(blamed) and case.fault not in ("FILE", "--set"):
                    elsewhere[(command, case.fault, blamed)].append(outcome)
    print(f"\n{runs} runs in {time.monotonic() - start:.0f} s "
          f"(GEARPUMP_CACHE={os.environ['GEARPUMP_CACHE']})\n")
    print(f"{'command':<10}" + "".join(f"{c:>11}" for c in CLASSES) + f"{'total':>11}")
    for command, counts in table.items():
        print(f"{command:<10}" + "".join(f"{counts.get(c, 0):>11}" for c in CLASSES)
              + f"{sum(counts.values()):>11}")
    print("\nslowest run per subcommand:")
    for command, outcome in slowest.items():
        print(f"  {command:<9} {outcome.wall:6.1f} s  [{outcome.kind}] {outcome.command[:300]}")
    if args.refusals:
        print("\nrefusals:")
        for (command, family, sig), count in sorted(refusals.items()):
            print(f"  {command:<9} {family:<22} x{count:<3} {sig}")
    if elsewhere:
        print("\nrefusals that blame another key than the one given the hostile value "
              "(review: is the blamed key really at fault?):")
        for (command, fault, blamed), group in sorted(elsewhere.items()):
            shortest = min(group, key=lambda o: len(o.command))
            print(f"  {command:<9} {fault} -> {blamed} x{len(group)}: {shortest.stderr.strip()[:160]}"
                  f"\n      repro: {shortest.command}")
    for (command, kind, sig), group in sorted(failures.items()):
        case, shortest = min(group, key=lambda pair: len(pair[1].command))
        if args.minimise:
            case, shortest = minimise(case, shortest)
        print(f"\n{command} / {kind} x{len(group)}: {sig}\n{shortest.report()}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
