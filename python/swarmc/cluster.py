"""``swarmc_cli COMMAND ... --scheduler ADDRESS``: the command on a Dask cluster.

swarmc_cli hands a command given ``--scheduler`` to this module (``python -m
swarmc.cluster optimize FILE ... --scheduler tcp://host:8786``) with the same
arguments, since only Python speaks Dask. It keeps the CLI's conventions: a
line a generation and the summary on stdout, bad input exit 2 with one line
``swarmc_cli: error: ...`` on stderr, a failed run (or a lost scheduler) 1,
Ctrl-C or SIGTERM 130 after writing the best so far to ``--json``. Commands:
``optimize`` and ``ensemble`` (the local command's summary, and its JSON
through ``--json``).
"""

from __future__ import annotations

import argparse
import json
import math
import signal
import sys
import tomllib

from . import _core
from .executor_pool import ensemble as ensemble_on
from .executors import SchedulerLost
from .optimize import optimize
from .scenario import Scenario
from .simulation import simulate

BAD_INPUT, FAILED, INTERRUPTED = 2, 1, 130
_TYPES = {"integer": int, "real": float, "choice": str}
# The optimiser options with a flag each, as swarmc_cli names them: the engine's option table.
_OPTIONS = dict(_core.optimizer_options())
# The solver keywords swarmc_cli ensemble takes as flags besides --max-steps (an ensemble has no --outputs).
_SOLVER_FLAGS = {name: kind for name, kind, _ in _core.SOLVER_KEYWORDS if name not in ("outputs", "max_steps")}


class _BadInput(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise _BadInput(message)


def _command(commands, name: str):
    """A subcommand with the flags every cluster command shares (as swarmc_cli has them)."""
    cmd = commands.add_parser(name, add_help=False)
    cmd.add_argument("file")
    cmd.add_argument("--set", action="append", default=[])
    cmd.add_argument("--bounds", action="append", default=[])
    cmd.add_argument("--max-steps", type=int)
    cmd.add_argument("--threads", type=int)
    cmd.add_argument("--json")
    cmd.add_argument("--scheduler", required=True)
    return cmd


def _parser() -> argparse.ArgumentParser:
    top = _Parser(prog="swarmc_cli", add_help=False)
    commands = top.add_subparsers(dest="command", required=True, parser_class=_Parser)
    opt = _command(commands, "optimize")
    opt.add_argument("--outputs", type=int)
    opt.add_argument("--method")
    for key in _OPTIONS:
        flags = ["--" + key.replace("_", "-")] + (["--generations"] if key == "max_generations" else [])
        opt.add_argument(*flags, dest=key, type=_TYPES[_OPTIONS[key]])
    opt.add_argument("--csv")
    opt.add_argument("--save-scenario")
    opt.add_argument("--quiet", action="store_true")
    ens = _command(commands, "ensemble")
    ens.add_argument("--samples", type=int)
    ens.add_argument("--seed", type=int)
    ens.add_argument("--export-sample", type=int)
    ens.add_argument("--out")
    for key, kind in _SOLVER_FLAGS.items():
        ens.add_argument("--" + key.replace("_", "-"), dest=key, type=_TYPES[kind])
    return top


def _edited(args) -> Scenario:
    """The scenario file with --set, --bounds and the optimiser's flags applied, as swarmc_cli does."""
    d = _edited_dict(args)
    table = d.setdefault("optimizer", {})
    if args.method is not None:
        table["method"] = args.method
    table.update({k: getattr(args, k) for k in _OPTIONS if getattr(args, k) is not None})
    return Scenario.from_dict(d)


def _edited_dict(args) -> dict:
    """The scenario file as a dict with --set (a TOML value, else a string) and --bounds applied."""
    d = Scenario.load(args.file).to_dict()
    for assignment in args.set:
        key, eq, text = assignment.partition("=")
        if not eq or not key:
            raise ValueError(f"--set {assignment}: expected KEY=VALUE, e.g. potential.C_h=0.5")
        try:
            value = tomllib.loads(f"value = {text}")["value"]
        except tomllib.TOMLDecodeError:
            value = text
        *tables, name = key.split(".")
        at = d
        for part in tables:
            at = at.setdefault(part, {})
            if not isinstance(at, dict):
                raise ValueError(f"--set {assignment}: {part} is not a table")
        at[name] = value
    if args.bounds:
        bounds = {}
        for text in args.bounds:
            name, _, span = text.partition("=")
            lo, _, hi = span.partition(":")
            try:
                bounds[name] = [float(lo), float(hi)]
            except ValueError:
                raise ValueError(f"--bounds {text}: expected NAME=LO:HI, e.g. C_h=0.1:2") from None
        d.setdefault("optimizer", {})["bounds"] = bounds
    return d


def _line(record, initial_fuel):
    cut = (f" (cut {100 * (1 - record['best'] / initial_fuel):5.1f}%)" if record["best_violation"] == 0
           else f" (infeasible, violation {record['best_violation']:.3g})")
    print(f"gen {record['generation']:4d}  sims {record['evaluations']:5d}  best {record['best']:.8g}{cut}  "
          f"mean {record['mean']:.6g}  feasible {record['feasible']}/{record['candidates']}  "
          f"failed {record['failed']}  {record['seconds']:.2f} s", flush=True)


def _optimize(args) -> int:
    import distributed

    if args.threads is not None:
        _core.check_threads(args.threads)
    for key in ("json", "csv", "save_scenario"):
        if getattr(args, key):
            _core.check_output_path("--" + key.replace("_", "-"), getattr(args, key))
    sc = _edited(args)
    initial = simulate(sc, max_steps=args.max_steps)
    client = _connect(args.scheduler)
    print(f"{sc.optimizer['method']} on {args.file} (Dask scheduler {args.scheduler}): {len(sc.optimizer['bounds'])} "
          f"free parameters, budget {sc.optimizer['max_evaluations']} simulations; initial fuel "
          f"{initial.total_fuel:.10g} ({'feasible' if initial.feasible else 'infeasible'})", flush=True)
    callback = None if args.quiet else (lambda rec: _line(rec, initial.total_fuel))
    code = 0
    try:
        res = optimize(sc, executor=client, callback=callback, progress=False, threads=args.threads,
                       max_steps=args.max_steps)
    except SchedulerLost as lost:
        res, code = lost.result, FAILED
        print(f"swarmc_cli: error: {lost}", file=sys.stderr)
    finally:
        client.close()
    interrupted = res.message.startswith("interrupted")
    print(f"{res.method}: {res.message}")
    failure = f" (first: {res.failure})" if res.failure else ""
    print(f"simulations {res.nfev} in {res.ngen} generations, {res.nfail} failed{failure}")
    if math.isfinite(res.violation) and not interrupted and code == 0:
        for name, value in res.x.items():
            print(f"  {name:<4} = {value:.10g}")
        print(f"fuel {initial.total_fuel:.10g} -> {res.fun:.10g} (cut {100 * res.cut:.1f}%), "
              f"{'feasible' if res.feasible else 'INFEASIBLE'}")
        optimum = simulate(res.scenario, outputs=args.outputs, max_steps=args.max_steps)
        print(repr(optimum))
        if args.csv:
            optimum.write_csv(args.csv)
        if args.save_scenario:
            res.scenario.save(args.save_scenario)
    if args.json:
        _core.write_file(args.json, json.dumps(res.to_dict(), indent=1).encode())
    return INTERRUPTED if interrupted else code


def _connect(address: str):
    import distributed

    try:
        return distributed.Client(address, timeout=30)
    except (OSError, TimeoutError, ValueError) as e:
        raise SchedulerLost(f"--scheduler {address}: cannot connect: {e}", address) from e


def _ensemble(args) -> int:
    """swarmc_cli ensemble on the cluster: the local command's summary and --json (ensemble_json)."""
    if args.threads is not None:
        try:
            _core.check_threads(args.threads)
        except ValueError as e:
            raise ValueError(f"--{e}") from None
    if args.export_sample is not None and not args.out:
        raise ValueError("--export-sample needs --out SAMPLE.toml")
    if args.out and args.export_sample is None:
        raise ValueError("--out needs --export-sample S")
    for key in ("json", "out"):
        if getattr(args, key):
            _core.check_output_path("--" + key, getattr(args, key))
    sc = Scenario.from_dict(_edited_dict(args))
    if sc.uncertainty is None:
        raise ValueError(f"{args.file}: no [uncertainty] table to sample")
    table = dict(sc.uncertainty)
    table.update({k: getattr(args, k) for k in ("samples", "seed") if getattr(args, k) is not None})
    sc = sc.replace(uncertainty=table)
    if args.export_sample is not None:  # nothing to run: the sample is drawn here
        sample = _core.sample_scenario(sc._core, args.export_sample)
        _core.write_file(args.out, sample.to_toml().encode())
        return 0
    client = _connect(args.scheduler)
    try:
        _, summary, text = ensemble_on(client, sc, samples=None, seed=None, params=None, threads=args.threads,
                                 chunk_size=None, options=_solver_options(args))
    finally:
        client.close()
    if args.json:
        _core.write_file(args.json, text.encode())
    print(summary, end="", flush=True)
    return 0


def _solver_options(args) -> dict:
    """The solver flags given, as ensemble()'s keywords (absent: the engine's default)."""
    given = {key: getattr(args, key) for key in ["max_steps", *_SOLVER_FLAGS]}
    return {key: value for key, value in given.items() if value is not None}


def main(argv=None) -> int:
    """Run a swarmc_cli command line on a Dask cluster; returns the exit code."""
    signal.signal(signal.SIGTERM, signal.default_int_handler)  # SIGTERM stops like Ctrl-C
    try:
        args = _parser().parse_args(argv)
        return _ensemble(args) if args.command == "ensemble" else _optimize(args)
    except (_BadInput, ValueError, TypeError) as e:
        print(f"swarmc_cli: error: {e}", file=sys.stderr)
        return BAD_INPUT
    except (SchedulerLost, RuntimeError) as e:
        print(f"swarmc_cli: error: {e}", file=sys.stderr)
        return FAILED
    except KeyboardInterrupt:
        print("swarmc_cli: error: interrupted", file=sys.stderr)
        return INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
