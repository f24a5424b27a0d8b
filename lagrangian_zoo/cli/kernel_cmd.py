"""lagrangian-zoo kernel [status|build] [--force] [--json]: the compiled RK4 kernel."""
import json
import time



def add_parser(sub):
    p = sub.add_parser("kernel", help="status or build of the compiled RK4 kernel",
                       description="The compiled RK4 kernel runs simulate's and the batch engine's fixed-step loop "
                                   "in C++ (Pinocchio's ABA, no Python per step). It is built once per machine on "
                                   "first use (LAGRANGIAN_ZOO_KERNEL=auto), into LAGRANGIAN_ZOO_CACHE; without a "
                                   "C++ compiler the Python path is used. `build` builds it now.")
    p.add_argument("action", nargs="?", choices=("status", "build"), default="status")
    p.add_argument("--force", action="store_true", help="rebuild even if built")
    p.add_argument("--json", action="store_true", help="print the status as JSON")
    p.set_defaults(run=run)


def run(args):
    from .. import kernel
    if args.action == "build":
        start = time.perf_counter()
        path = kernel.build(force=args.force, log=lambda s: print(s, flush=True))
        print(f"kernel: {path} ({time.perf_counter() - start:.1f} s)")
    st = kernel.status()
    if args.json:
        print(json.dumps(st, indent=2))
    else:
        for key, value in st.items():
            print(f"{key:8s} {value}")
    return 0
