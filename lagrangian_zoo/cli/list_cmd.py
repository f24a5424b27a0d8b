"""lagrangian-zoo list [NAME]"""
import inspect



def add_parser(sub):
    p = sub.add_parser("list", help="list the mechanisms; with NAME, its parameters, scenarios and options",
                       description="List the mechanisms. With NAME: its parameters (defaults, units, sources), "
                                   "coordinates, variants, equilibria and scenarios with their options.")
    p.add_argument("name", nargs="?", help="a mechanism to describe in full")
    p.set_defaults(run=run)


def describe(name: str) -> str:
    from ..mechanisms import get
    spec = get(name)
    defaults = spec.resolve({})
    lines = [f"{spec.name}: {spec.title}", f"paper: {spec.reference()}", "",
             f"coordinates: {', '.join(spec.coordinates.names)}; actuated joints: {', '.join(spec.actuated)}",
             f"variants: {', '.join(spec.variants)}"]
    if spec.equilibria:
        lines.append(f"equilibria: {', '.join(spec.equilibria)}")
    w = max([len("parameter"), *(len(p.name) for p in spec.parameters)])   # columns fit the longest entry
    u = max([len("unit"), *(len(p.unit) for p in spec.parameters)])
    lines += ["", f"{'parameter':{w}s} {'default':>12s} {'':9s} {'unit':{u}s} meaning [source]"]
    for p in spec.parameters:
        derived = "(derived)" if callable(p.default) else ""
        lines.append(f"{p.name:{w}s} {_number(defaults[p.name]):>12s} {derived:9s} {p.unit:{u}s} {p.doc} [{p.source}]")
    lines += ["", "scenarios (options: --option KEY=VALUE, or run_scenario(..., options={...})):"]
    for sc, factory in spec.scenarios.items():
        doc = (inspect.getdoc(factory) or "").split("\n\n")[0].replace("\n", " ")
        mark = " (default)" if sc == spec.default_scenario else ""
        lines.append(f"  {sc}{mark}: {doc}")
        options = [f"{k}={_value(v.default)}" for k, v in inspect.signature(factory).parameters.items()
                   if k != "mech" and v.default is not inspect.Parameter.empty]
        if options:
            lines.append(f"      options: {', '.join(options)}")
    return "\n".join(lines)


def _number(x) -> str:
    """Six significant digits: 0.379073, 1.66667e-03, 9.81."""
    return f"{x:.6g}"


def _value(v) -> str:
    """An option's default as Python writes it, numbers to 6 significant digits: (0.379073, 0.379073)."""
    if isinstance(v, bool) or v is None or isinstance(v, str):
        return repr(v)
    if isinstance(v, (int, float)):
        return _number(v)
    try:
        items = [float(x) for x in v]
    except (TypeError, ValueError):
        return repr(v)
    inner = ", ".join(_number(x) for x in items)
    return f"({inner})" if isinstance(v, tuple) else f"[{inner}]"


def run(args):
    from ..mechanisms import get, names
    if args.name:
        print(describe(args.name))
        return 0
    for name in names():
        spec = get(name)
        print(f"{name:18s} {spec.title}")
        print(f"{'':18s} scenarios: {', '.join(spec.scenarios)} (default {spec.default_scenario})")
        print(f"{'':18s} variants:  {', '.join(spec.variants)}")
    print("\n`lagrangian-zoo list NAME` shows a mechanism's parameters, scenarios and their options.")
    return 0
