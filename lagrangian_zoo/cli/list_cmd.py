"""lagrangian-zoo list"""
from ..mechanism import list_mechanisms
from ..mechanisms import get


def add_parser(sub):
    p = sub.add_parser("list", help="list the mechanisms, their scenarios and variants",
                       description="List the mechanisms, their scenarios and variants.")
    p.set_defaults(run=run)


def run(args):
    for name in list_mechanisms():
        spec = get(name)
        print(f"{name:18s} {spec.title}")
        print(f"{'':18s} scenarios: {', '.join(spec.scenarios)} (default {spec.default_scenario})")
        print(f"{'':18s} variants:  {', '.join(spec.variants)}")
    return 0
