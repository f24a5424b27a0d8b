"""lagrangian-zoo replay FILE.npz -o FILE.html"""
from .common import writable_output


def add_parser(sub):
    p = sub.add_parser("replay", help="write a trajectory as one self-contained offline HTML page",
                       description="Write a self-contained HTML replay (meshcat viewer inlined, "
                                   "no server, no network).")
    p.add_argument("trajectory", help="trajectory file (.npz) written by `simulate`")
    p.add_argument("-o", "--output", required=True, help="HTML file to write (.html or .htm)")
    p.add_argument("--fps", type=float, default=30.0, help="frames per second of the replay (default 30)")
    p.set_defaults(run=run)


def run(args):
    from ..replay import html_path, write_replay
    from ..trajectory import Trajectory
    html_path(args.output)  # before the trajectory is read
    traj = Trajectory.load(args.trajectory)
    path = writable_output(args.output, "replay")
    info = write_replay(traj, path, fps=args.fps)
    print(f"wrote {path} ({info['frames']} frames at {info['fps']:g} fps, {info['bytes'] / 1e6:.2f} MB)")
    return 0
