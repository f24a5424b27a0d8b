"""lagrangian-zoo list [NAME]"""
import inspect

from ..mechanism import list_mechanisms
from ..mechanisms import get


def add_parser(sub):
    p = sub.add_parser("list", help="list the mechanisms; with NAME, its parameters, scenarios and options",
                       description="List the mechanisms. With NAME: its parameters (defaults, units, sources), "
                                   "coordinates, variants, equilibria and scenarios with their options.")
    p.add_argument("name", nargs="?", help="a mechanism to describe in full")
    p.set_defaults(run=run)


def describe(name: str) -> str:
    spec = get(name)
    defaults = spec.resolve({})
    lines = [f"{spec.name}: {spec.title}", f"paper: {spec.reference()}", "",
             f"coordinates: {', '.join(spec.coordinates.names)}; actuated joints: {', '.join(spec.actuated)}",
             f"variants: {', '.join(spec.variants)}"]
    if spec.equilibria:
        lines.append(f"equilibria: {', '.join(spec.equilibria)}")
    lines += ["", f"{'parameter':10s} {'default':>18s}  {'unit':10s} meaning [source]"]
    for p in spec.parameters:
        shown = f"{defaults[p.name]:g}" + (" (derived)" if callable(p.default) else "")
        lines.append(f"{p.name:10s} {shown:>18s}  {p.unit:10s} {p.doc} [{p.source}]")
    lines += ["", "scenarios (options: --option KEY=VALUE, or run_scenario(..., options={...})):"]
    for sc, factory in spec.scenarios.items():
        doc = (inspect.getdoc(factory) or "").split("\n\n")[0].replace("\n", " ")
        mark = " (default)" if sc == spec.default_scenario else ""
        lines.append(f"  {sc}{mark}: {doc}")
        options = [f"{k}={v.default!r}" for k, v in inspect.signature(factory).parameters.items()
                   if k != "mech" and v.default is not inspect.Parameter.empty]
        if options:
            lines.append(f"      options: {', '.join(options)}")
    return "\n".join(lines)


def run(args):
    if args.name:
        print(describe(args.name))
        return 0
    for name in list_mechanisms():
        spec = get(name)
        print(f"{name:18s} {spec.title}")
        print(f"{'':18s} scenarios: {', '.join(spec.scenarios)} (default {spec.default_scenario})")
        print(f"{'':18s} variants:  {', '.join(spec.variants)}")
    print("\n`lagrangian-zoo list NAME` shows a mechanism's parameters, scenarios and their options.")
    return 0
