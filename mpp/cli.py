"""The ``mpp`` command line. Bad input exits 2 with one line; infeasible plans exit 1."""

from __future__ import annotations

import argparse
import json
import logging
import sys
from collections.abc import Sequence
from pathlib import Path

from mpp.cache import Cache
from mpp.errors import InfeasibleError, MppError, NoPlanError
from mpp.evaluate import Evaluation, evaluate
from mpp.io import load_instance, load_plan
from mpp.model import OBJECTIVES, Instance
from mpp.output import check_file, check_folder

EXIT_OK, EXIT_INFEASIBLE, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130
SCHEDULER_HELP = ("a Dask scheduler (e.g. tcp://10.0.0.5:8786) to run independent work on "
                  "(pip install 'mpp[dask]'; docs/distributed.md)")


class _Parser(argparse.ArgumentParser):
    """argparse that reports usage errors as one line and exit code 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(EXIT_BAD_INPUT, f"mpp: error: {message} (see mpp --help)\n")


def main(argv: Sequence[str] | None = None) -> int:
    parser = _Parser(prog="mpp", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("validate", help="check an instance file")
    p.add_argument("instance")
    p.set_defaults(run=_validate)

    p = sub.add_parser("evaluate", help="judge a plan: objectives or violations")
    p.add_argument("instance")
    p.add_argument("plan")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=_evaluate)

    p = sub.add_parser("optimize", help="an optimal plan for one or more objectives")
    p.add_argument("instance")
    p.add_argument("--objective", action="append", required=True, choices=OBJECTIVES,
                   help="objective to minimise; repeat for a lexicographic order")
    p.add_argument("--bound", action="append", default=[], metavar="NAME=MAX",
                   help="upper bound on an objective, e.g. fuel_kg=800")
    p.add_argument("--time-limit", type=float, default=None, metavar="S")
    p.add_argument("--workers", type=int, default=None)
    p.add_argument("-o", "--output", metavar="PLAN.json", help="write the plan here")
    p.add_argument("--force", action="store_true", help="overwrite an existing output")
    p.set_defaults(run=_optimize)

    p = sub.add_parser("front", help="the Pareto front: exact (CP-SAT) or GA")
    p.add_argument("instance")
    p.add_argument("--objectives", default="distance_nm,makespan_h",
                   help="comma-separated objectives (default: distance_nm,makespan_h)")
    p.add_argument("--method", choices=("exact", "hybrid", "ga"), default="exact",
                   help="exact (CP-SAT epsilon-constraint), hybrid (regret insertion and "
                        "large-neighbourhood search, 60 s unless --time-limit) or ga")
    p.add_argument("--time-limit", type=float, default=None, metavar="S")
    p.add_argument("--workers", type=int, default=None, help="CP-SAT workers per solve")
    p.add_argument("--seed", type=int, default=0, help="GA seed")
    p.add_argument("--population", type=int, default=None,
                   help="GA population and lambda (mu becomes a tenth of it)")
    p.add_argument("--generations", type=int, default=None, help="GA generations")
    p.add_argument("--preset", choices=("fast", "paper"), default="fast",
                   help="GA parameters: 'fast' (GAParams.fast, tuned against the exact "
                        "fronts) or 'paper' (population 1000); default fast")
    p.add_argument("--repair", action="store_true",
                   help="GA: complete infeasible plans with CP-SAT (mpp.cp.complete)")
    p.add_argument("--scheduler", metavar="ADDRESS", help=SCHEDULER_HELP)
    p.add_argument("-o", "--output", metavar="FRONT.json", help="write the front here")
    p.add_argument("--force", action="store_true", help="overwrite an existing output")
    p.set_defaults(run=_front)

    p = sub.add_parser("export", help="write a plan as GeoJSON or QGroundControl missions")
    p.add_argument("instance")
    p.add_argument("plan")
    p.add_argument("--format", choices=("geojson", "qgc"), required=True,
                   help="geojson: one FeatureCollection; qgc: one .plan file per flying UAV")
    p.add_argument("-o", "--output", metavar="OUT",
                   help="geojson: the file (default <plan stem>.geojson); qgc: the directory "
                        "of the <plan stem>-<uav>.plan files (default .)")
    p.add_argument("--force", action="store_true", help="overwrite existing outputs")
    p.set_defaults(run=_export)

    p = sub.add_parser("solve", help="the main job: a front, its plans, pictures and exports")
    p.add_argument("instance")
    p.add_argument("-o", "--output", metavar="DIR",
                   help="output folder (default: out/<instance name>)")
    p.add_argument("--objectives", default="distance_nm,makespan_h",
                   help="comma-separated objectives (default: distance_nm,makespan_h)")
    p.add_argument("--method", choices=("auto", "exact", "hybrid", "ga"), default="auto",
                   help="auto (default): the exact front up to 12 tasks if proven within "
                        "half the time limit, else the hybrid heuristic (regret insertion "
                        "and large-neighbourhood search) for the rest")
    p.add_argument("--time-limit", type=float, default=60.0, metavar="S",
                   help="seconds in all (default 60)")
    p.add_argument("--seed", type=int, default=0, help="seed of the heuristic / GA")
    p.add_argument("--scheduler", metavar="ADDRESS", help=SCHEDULER_HELP)
    p.add_argument("--searches", type=int, default=None, metavar="N",
                   help="the hybrid as N independent searches side by side, merged (on "
                        "the cluster, or on N local processes; default with --scheduler: "
                        "one per worker thread)")
    p.add_argument("--force", action="store_true", help="replace an existing output folder")
    p.set_defaults(run=_solve)

    p = sub.add_parser("report", help="the planner's HTML report of a front")
    p.add_argument("instance")
    p.add_argument("front", help="an mpp-front/1 file of the instance")
    p.add_argument("-o", "--output", required=True, metavar="REPORT.html")
    p.add_argument("--force", action="store_true", help="overwrite an existing output")
    p.set_defaults(run=_report)

    p = sub.add_parser("compare", help="a campaign: methods x seeds on missions against "
                                       "their exact fronts (the paper's Table 10)")
    p.add_argument("instances", nargs="+", metavar="INSTANCE")
    p.add_argument("--seeds", type=int, default=10, metavar="N", help="seeds 0..N-1 (default 10)")
    p.add_argument("--objectives", default="distance_nm,makespan_h",
                   help="comma-separated objectives (default: distance_nm,makespan_h)")
    p.add_argument("--methods", default="ga",
                   help="comma-separated, of ga, ga-repair, hybrid (default: ga)")
    p.add_argument("--scheduler", metavar="ADDRESS", help=SCHEDULER_HELP)
    p.add_argument("--processes", type=int, default=None, metavar="N",
                   help="without --scheduler: N local worker processes (default 1)")
    p.add_argument("--fronts", metavar="DIR",
                   help="stored fronts DIR/<instance stem>__<objectives joined by __>.json, "
                        "used where present instead of computing them")
    p.add_argument("--cache", metavar="DIR",
                   help="cache of proven exact fronts (default ~/.cache/mpp/fronts)")
    p.add_argument("--no-cache", action="store_true", help="neither read nor write the cache")
    p.add_argument("--exact-time-limit", type=float, default=300.0, metavar="S",
                   help="seconds per exact front before the best known front is used "
                        "(default 300)")
    p.add_argument("--max-subsolves", type=int, default=None, metavar="N",
                   help="CP-SAT sub-solves per exact front (a machine-independent budget)")
    p.add_argument("--generations", type=int, default=None, metavar="G",
                   help="GA generation cap (default: GAParams.fast's 60)")
    p.add_argument("--iterations", type=int, default=2000, metavar="N",
                   help="steps of a hybrid run (default 2000)")
    p.add_argument("-o", "--output", metavar="DIR", default=None,
                   help="output folder (default: out/compare)")
    p.add_argument("--force", action="store_true", help="replace an existing output folder")
    p.set_defaults(run=_compare)

    p = sub.add_parser("generate", help="a random mission, feasible by construction")
    p.add_argument("--tasks", type=int, required=True, metavar="N")
    p.add_argument("--uavs", type=int, required=True, metavar="M")
    p.add_argument("--gcss", type=int, default=3, metavar="G", help="default 3")
    p.add_argument("--nfzs", type=int, default=4, metavar="K", help="default 4")
    p.add_argument("--fixed-share", type=float, default=0.3, metavar="F",
                   help="share of tasks with fixed windows (default 0.3)")
    p.add_argument("--dependencies", type=int, default=None, metavar="D",
                   help="number of dependencies (default N // 5)")
    p.add_argument("--seed", type=int, required=True, metavar="S")
    p.add_argument("-o", "--output", required=True, metavar="INSTANCE.json")
    p.add_argument("--plan", metavar="REFERENCE.json", help="write the reference plan here")
    p.add_argument("--force", action="store_true", help="overwrite existing outputs")
    p.set_defaults(run=_generate)

    args = parser.parse_args(argv)
    args.argv = None if argv is None else list(argv)[1:]
    _print_progress("mpp.mobb")
    try:
        return args.run(args)
    except InfeasibleError as exc:  # a well-formed mission without a plan: say why
        print(f"infeasible: {exc}")
        return EXIT_INFEASIBLE
    except NoPlanError as exc:
        print(f"no plan: {exc}")
        return EXIT_INFEASIBLE
    except MppError as exc:
        message = "\\n".join(str(exc).splitlines())  # ids may hold line breaks: one line
        print(f"mpp: error: {message}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("mpp: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # the reader of our output went away (e.g. `| head`)
        sys.stderr.close()
        return EXIT_OK


def _validate(args: argparse.Namespace) -> int:
    instance = load_instance(args.instance)
    fixed = sum(t.fixed for t in instance.tasks)
    print(f"{args.instance}: valid instance {instance.name!r}: {len(instance.tasks)} tasks "
          f"({fixed} fixed), {len(instance.uavs)} UAVs, {len(instance.gcss)} GCSs, "
          f"{len(instance.nfzs)} NFZs, {len(instance.dependencies)} dependencies")
    return EXIT_OK


def _evaluate(args: argparse.Namespace) -> int:
    instance = load_instance(args.instance)
    plan = load_plan(args.plan, instance)
    verdict = evaluate(instance, plan)
    if args.json:
        print(json.dumps(evaluation_to_dict(verdict)))
    else:
        print(format_evaluation(instance, verdict))
    return EXIT_OK if verdict.feasible else EXIT_INFEASIBLE


def _parse_bounds(items: list[str]) -> dict[str, float]:
    bounds = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or name not in OBJECTIVES:
            raise MppError(f"--bound {item!r}: expected NAME=MAX with NAME one of "
                           f"{', '.join(OBJECTIVES)}")
        try:
            bounds[name] = float(value)
        except ValueError:
            raise MppError(f"--bound {item!r}: {value!r} is not a number") from None
    return bounds


def _optimize(args: argparse.Namespace) -> int:
    from mpp.cp.solve import Status, optimize
    from mpp.io import save_plan

    instance = load_instance(args.instance)
    bounds = _parse_bounds(args.bound)
    if args.output:
        check_file(args.output, force=args.force)  # before any work
    result = optimize(instance, args.objective, bounds, time_limit=args.time_limit,
                      workers=args.workers)
    if result.plan is None:
        print(f"{instance.name}: {result.status.value} ({result.seconds:.2f} s): no plan "
              + ("satisfies the bounds" if result.status == Status.INFEASIBLE
                 else "found within the time limit"))
        return EXIT_INFEASIBLE
    print(f"{instance.name}: {result.status.value} in {result.seconds:.2f} s; "
          f"{args.objective[0]} = {result.value:.4f} (bound {result.bound:.4f})")
    print(format_evaluation(instance, result.evaluation))
    if args.output:
        save_plan(args.output, result.plan, instance, force=True)
        print(f"plan written to {args.output}")
    return EXIT_OK


def _objective_list(text: str) -> tuple[str, ...]:
    names = tuple(n.strip() for n in text.split(",") if n.strip())
    for n in names:
        if n not in OBJECTIVES:
            raise MppError(f"--objectives: unknown objective {n!r} "
                           f"(known: {', '.join(OBJECTIVES)})")
    if not names or len(set(names)) != len(names):
        raise MppError("--objectives: give one or more distinct objectives")
    return names


def _front(args: argparse.Namespace) -> int:
    from mpp.io import save_front

    instance = load_instance(args.instance)
    objectives = _objective_list(args.objectives)
    if args.output:
        check_file(args.output, force=args.force)  # before any work
    if args.scheduler and args.method == "ga":
        raise MppError("--scheduler: applies to --method exact and hybrid, not ga")
    if args.method == "exact":
        front = _exact(instance, objectives, args)
    elif args.method == "hybrid":
        front = _hybrid(instance, objectives, args)
    else:
        front = _ga(instance, objectives, args)
    print(format_front(front))
    if args.output:
        save_front(args.output, front, instance, force=True)
        print(f"front written to {args.output}", file=sys.stderr)
    return EXIT_OK


class _StderrLines(logging.Handler):
    """Log records as indented progress lines on the current ``sys.stderr``."""

    def emit(self, record: logging.LogRecord) -> None:
        print(f"  {self.format(record)}", file=sys.stderr, flush=True)


def _print_progress(logger: str) -> None:
    """Print ``logger``'s INFO records (the exact front's certificate steps) on stderr."""
    log = logging.getLogger(logger)
    if not any(isinstance(h, _StderrLines) for h in log.handlers):
        log.addHandler(_StderrLines())
    log.setLevel(logging.INFO)


def _exact(instance: Instance, objectives: tuple[str, ...], args: argparse.Namespace):
    from mpp.mobb import exact_front

    def progress(result) -> None:
        values = ", ".join(f"{n}={result.objectives[n]:.3f}" for n in objectives)
        print(f"  point: {values}", file=sys.stderr, flush=True)

    if args.scheduler and len(objectives) != 2:
        print("  note: --scheduler splits two-objective fronts only; this one is solved "
              "here", file=sys.stderr)
    if args.time_limit is None:  # proven, however long it takes
        from mpp.distributed import Pool

        with Pool(args.scheduler) as pool:
            return exact_front(instance, objectives, workers=args.workers, on_point=progress,
                               executor=pool.executor)
    from mpp.solve import solve  # anytime: completed by the hybrid if cut short

    return solve(instance, objectives, method="exact", time_limit=args.time_limit,
                 seed=args.seed, on_point=progress, on_progress=_search_progress(objectives),
                 scheduler=args.scheduler)


def _hybrid(instance: Instance, objectives: tuple[str, ...], args: argparse.Namespace):
    from mpp.solve import solve

    return solve(instance, objectives, method="hybrid", time_limit=args.time_limit or 60.0,
                 seed=args.seed, on_progress=_search_progress(objectives),
                 scheduler=args.scheduler)


def _search_progress(objectives: tuple[str, ...]):
    """A progress printer for the large-neighbourhood search (stderr)."""

    def show(steps: int, points: list) -> None:
        best = min(p[0] for p in points) if points else float("nan")
        print(f"  search: {steps} steps, front {len(points)}, best {objectives[0]} "
              f"{best:.4f}", file=sys.stderr, flush=True)

    return show


def _ga(instance: Instance, objectives: tuple[str, ...], args: argparse.Namespace):
    from mpp.ga import GAParams, nsga2

    params = GAParams.fast() if args.preset == "fast" else GAParams()
    changes: dict[str, object] = {}
    if args.population is not None:
        changes.update(population=args.population, lambda_=args.population,
                       mu=max(1, min(params.mu, args.population // 10)))
        if params.initial_population is not None:
            changes["initial_population"] = max(params.initial_population, args.population)
    if args.generations is not None:
        changes["generations"] = args.generations
    repair = None
    if args.repair:
        from mpp.cp.complete import repair_oracle

        repair = repair_oracle(instance, objectives[0])

    def progress(row) -> None:
        print(f"  generation {row.generation}: {row.evaluations} evaluations, "
              f"{row.feasible_share:.0%} feasible, front {row.front_size}, "
              f"{row.seconds:.1f} s", file=sys.stderr, flush=True)

    result = nsga2(instance, objectives, seed=args.seed, time_limit=args.time_limit,
                   params=params, repair=repair, progress=progress, **changes)
    if result.interrupted:
        print("  interrupted: the front of the last complete generation", file=sys.stderr)
    return result.front


def _solve(args: argparse.Namespace) -> int:
    from mpp.solve import solve, write_solution

    instance = load_instance(args.instance)
    objectives = _objective_list(args.objectives)
    target = Path(args.output or Path("out") / instance.name)
    check_folder(target, force=args.force)  # before any work

    def on_point(result) -> None:
        values = ", ".join(f"{n}={result.objectives[n]:.3f}" for n in objectives)
        print(f"  exact point: {values}", file=sys.stderr, flush=True)

    def on_generation(row) -> None:
        print(f"  GA generation {row.generation}: front {row.front_size}, "
              f"{row.evaluations} evaluations", file=sys.stderr, flush=True)

    print(f"solving {instance.name} ({args.method}, objectives {', '.join(objectives)}, "
          f"{args.time_limit:g} s)", file=sys.stderr, flush=True)
    front = solve(instance, objectives, method=args.method, time_limit=args.time_limit,
                  seed=args.seed, on_point=on_point, on_generation=on_generation,
                  on_progress=_search_progress(objectives), scheduler=args.scheduler,
                  searches=_positive(args.searches, "--searches"))
    print(format_front(front))
    if not front.exact:
        print("(heuristic: not proven Pareto-optimal)")
    print(_recommended(front))
    files = write_solution(instance, front, target, force=args.force)
    print(f"{len(files)} files written to {target}/ (report.html, front.json, plans/, "
          "pictures/, exports/)")
    return EXIT_OK


def _recommended(front) -> str:
    """The line naming the recommended plan and why (`mpp.recommend`)."""
    from mpp.recommend import recommendation

    chosen = recommendation(front)
    return f"recommended: plan {chosen.index + 1:02d} ({chosen.reason})"


def _report(args: argparse.Namespace) -> int:
    from mpp.io import load_front
    from mpp.report import write_report

    instance = load_instance(args.instance)
    front = load_front(args.front, instance)
    if front.instance != instance.name:
        raise MppError(f"{args.front}: a front of instance {front.instance!r}, not "
                       f"{instance.name!r}")
    check_file(args.output, force=args.force)  # before any work
    write_report(instance, front, args.output, force=True)
    print(f"{args.output}: report of {len(front)} plan(s); {_recommended(front)}")
    return EXIT_OK


def _positive(value: int | None, option: str) -> int | None:
    if value is not None and value < 1:
        raise MppError(f"{option}: must be 1 or more, not {value}")
    return value


def _compare(args: argparse.Namespace) -> int:
    from mpp.compare import METHODS, compare, write_campaign
    from mpp.compare.references import default_cache, stored
    from mpp.compare.report import summary_rows
    from mpp.ga import GAParams

    objectives = _objective_list(args.objectives)
    methods = tuple(m.strip() for m in args.methods.split(",") if m.strip())
    for m in methods:
        if m not in METHODS:
            raise MppError(f"--methods: unknown method {m!r} (known: {', '.join(METHODS)})")
    if not methods or len(set(methods)) != len(methods):
        raise MppError("--methods: give one or more distinct methods")
    for value, option in ((args.seeds, "--seeds"), (args.iterations, "--iterations"),
                          (args.generations, "--generations"), (args.processes, "--processes"),
                          (args.max_subsolves, "--max-subsolves")):
        _positive(value, option)
    if args.exact_time_limit is not None and not args.exact_time_limit > 0:
        raise MppError(f"--exact-time-limit: must be positive seconds, not "
                       f"{args.exact_time_limit:g}")
    target = Path(args.output or Path("out") / "compare")
    check_folder(target, force=args.force)  # before any work
    missions: dict[str, Instance] = {}
    references = {}
    for path in args.instances:
        label = Path(path).stem
        if label in missions:
            raise MppError(f"{path}: a second mission named {label!r} (file stems label "
                           "the missions: rename one)")
        missions[label] = load_instance(path)
        front_file = Path(args.fronts or "") / f"{label}__{'__'.join(objectives)}.json"
        if args.fronts and front_file.is_file():
            references[label] = stored(front_file, missions[label], objectives)
    changes = {} if args.generations is None else {"generations": args.generations}
    campaign = compare(missions, objectives, seeds=range(args.seeds), methods=methods,
                       ga_params=GAParams.fast(**changes), iterations=args.iterations,
                       references=references,
                       cache=None if args.no_cache else Cache(args.cache) if args.cache
                       else default_cache(),
                       exact_time_limit=args.exact_time_limit,
                       max_subsolves=args.max_subsolves, scheduler=args.scheduler,
                       processes=args.processes, progress=True)
    for label, ref in campaign.references.items():
        if not ref.proven:
            print(f"{label}: exact front not proven within its budget; compared against "
                  "the best known front", file=sys.stderr)
    print(f"{'mission':<12}{'method':<11}{'median gap':>12}{'max gap':>11}  reached")
    for r in summary_rows(campaign):
        print(f"{r['instance']:<12}{r['method']:<11}{r['median_gap']:12.2e}"
              f"{r['max_gap']:11.2e}  {r['reached']}/{r['runs']}")
    command = "mpp compare " + " ".join(sys.argv[2:] if args.argv is None else args.argv)
    files = write_campaign(campaign, target, force=args.force, command=command.strip())
    print(f"{len(campaign.runs)} runs in {campaign.seconds:.1f} s on {campaign.workers} "
          f"worker(s); {len(files)} files written to {target}/ (table.md, table.csv, "
          "runs.csv, fronts/, summary.png)")
    return EXIT_OK


def _generate(args: argparse.Namespace) -> int:
    from mpp.generator import generate
    from mpp.io import write_json

    for path in (args.output, args.plan):  # before any work
        if path:
            check_file(path, force=args.force)
    mission = generate(args.tasks, args.uavs, args.gcss, args.nfzs,
                       fixed_share=args.fixed_share, dependencies=args.dependencies,
                       seed=args.seed)
    write_json(args.output, mission.instance_data, force=True)
    print(f"{args.output}: {mission.instance.name}")
    if args.plan:
        write_json(args.plan, mission.plan_data, force=True)
        print(f"{args.plan}: reference plan")
    print(format_evaluation(mission.instance, mission.evaluation))
    return EXIT_OK


def format_front(front) -> str:
    """A table of a front: one row per point."""
    lines = [f"{front.instance}: {len(front)} point(s), method {front.method}, "
             f"exact {str(front.exact).lower()}"]
    from mpp.mobb.region import point_bound

    lower = front.stats.get("lower_bounds")
    head = [f"{n:>14}" for n in front.objectives]
    if lower is not None:
        head += [f"{'bound ' + front.objectives[0]:>20}", f"{'found by':>9}"]
    lines.append("  ".join(head) + "  uavs used")
    provenance = front.provenance()
    for k, (point, plan) in enumerate(zip(front.points, front.plans, strict=True)):
        used = " ".join(u for u, up in plan.uavs.items() if up.sequence)
        cells = [f"{v:14.4f}" for v in point]
        if lower is not None:
            cells += [f"{point_bound(point, lower):20.4f}", f"{provenance[k]:>9}"]
        lines.append("  ".join(cells) + f"  {used}")
    if lower is not None:
        gap = front.stats.get("gap")
        lines.append("certified gap: " + ("unbounded (a lower bound is still 0)" if gap is None
                                          else f"{gap:.2%}") +
                     f" (every plan is within it, in every objective, of a point above; "
                     f"lower bound set of {len(lower)} corner(s))")
    return "\n".join(lines)


def _export(args: argparse.Namespace) -> int:
    """``mpp export``: GeoJSON of any timed plan; QGC missions of a feasible plan only."""
    from mpp.export import plan_to_geojson, plan_to_qgc
    from mpp.io import write_json

    instance = load_instance(args.instance)
    plan = load_plan(args.plan, instance)
    stem = Path(args.plan).stem
    verdict = evaluate(instance, plan)
    if args.format == "geojson":
        outputs = {Path(args.output or f"{stem}.geojson"): plan_to_geojson(instance, plan)}
    else:
        if not verdict.feasible:
            print(f"{args.plan}: infeasible plan, not exported as QGC missions "
                  f"({len(verdict.violations)} violation(s); first: {verdict.violations[0]})")
            return EXIT_INFEASIBLE
        folder = Path(args.output or ".")
        outputs = {folder / f"{stem}-{u}.plan": plan_to_qgc(instance, plan, u)
                   for u in verdict.timelines}
    for path in outputs:  # all refusals before the first file is written
        check_file(path, force=args.force)
    for path, data in outputs.items():
        write_json(path, data, force=True)
        print(path)
    if not verdict.feasible:
        print(f"mpp: note: the plan is infeasible ({len(verdict.violations)} violation(s))",
              file=sys.stderr)
    return EXIT_OK


def evaluation_to_dict(verdict: Evaluation) -> dict:
    """The JSON form of an `Evaluation` (``mpp evaluate --json``)."""
    return {
        "feasible": verdict.feasible,
        "violations": [{"rule": v.rule, "message": v.message, "elements": list(v.elements)}
                       for v in verdict.violations],
        "objectives": dict(verdict.objectives) if verdict.objectives is not None else None,
        "uavs": {u: {"departure_h": t.departure_h, "return_h": t.return_h,
                     "flight_time_h": t.flight_time_h, "distance_nm": t.distance_nm,
                     "fuel_kg": t.fuel_kg, "cost": t.cost,
                     "tasks": [v.task for v in t.visits]}
                 for u, t in verdict.timelines.items()},
    }


def format_evaluation(instance: Instance, verdict: Evaluation) -> str:
    """A human-readable table of an `Evaluation`."""
    lines = [f"{instance.name}: {'FEASIBLE' if verdict.feasible else 'INFEASIBLE'}"]
    if verdict.objectives is not None:
        lines.append("  ".join(f"{k}={verdict.objectives[k]:.3f}" for k in OBJECTIVES))
    if verdict.timelines:
        lines.append(f"{'uav':<8}{'depart_h':>9}{'return_h':>9}{'flight_h':>9}"
                     f"{'dist_nm':>10}{'fuel_kg':>10}{'cost':>9}  tasks")
        for u, t in verdict.timelines.items():
            lines.append(f"{u:<8}{t.departure_h:9.3f}{t.return_h:9.3f}{t.flight_time_h:9.3f}"
                         f"{t.distance_nm:10.2f}{t.fuel_kg:10.2f}{t.cost:9.2f}  "
                         + " ".join(v.task for v in t.visits))
    for v in verdict.violations:
        lines.append(f"violation {v}")
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
