"""Replay pages in a real browser: Debian's headless Chromium driven by Playwright (no browser
download: ``executable_path`` is the system's chromium, which .ci/run installs when missing).

For every registered mechanism: no console error, no network request, a 3-D canvas that is not
blank (the mechanism's own pixels, found by hiding it), an animation that moves (two screenshots a
second apart differ), a caption naming the mechanism and scenario. For every field of a trajectory
file that reaches the page, a crafted .npz whose text is a script proves the script does not run;
a positive control (the same page with the JSON escaping switched off) proves the check would see it.
"""
import io
import json
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

import lagrangian_zoo as lz
from lagrangian_zoo.cli import main
from lagrangian_zoo.mechanisms import get
from lagrangian_zoo.replay import write_replay
from lagrangian_zoo.trajectory import Trajectory

pytestmark = pytest.mark.slow

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
# a closed network: no background requests, no component updates; WebGL by SwiftShader on the CPU
FLAGS = ["--no-sandbox", "--disable-gpu", "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--disable-background-networking", "--disable-component-update", "--no-first-run",
         "--disable-default-apps", "--disable-sync", "--metrics-recording-only", "--mute-audio"]
VIEW = {"width": 480, "height": 360}


@pytest.fixture(scope="module")
def browser():
    if not Path(CHROMIUM).is_file():
        pytest.fail("chromium not found: `apt-get install -y chromium` (.ci/run installs it)")
    from playwright.sync_api import sync_playwright
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        yield b
        b.close()


class Page:
    """A page opened from a file, with every console message, page error and request recorded."""

    def __init__(self, browser, path, canvas=True):
        self.page = browser.new_page(viewport=VIEW)
        self.errors, self.requests = [], []
        self.page.on("console", lambda m: self.errors.append(m.text) if m.type == "error" else None)
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.page.on("request", lambda r: self.requests.append(r.url))
        self.url = Path(path).resolve().as_uri()
        self.page.goto(self.url)  # returns after the load event: every inline script has run
        if canvas:
            self.page.wait_for_function("document.querySelector('canvas') !== null", timeout=10000)

    def pixels(self) -> np.ndarray:
        import matplotlib.image
        png = self.page.locator("canvas").first.screenshot()
        return (matplotlib.image.imread(io.BytesIO(png), format="png")[..., :3] * 255).astype(np.int16)

    def close(self):
        self.page.close()


def _moving_trajectory(name, scenario_run):
    """Of the mechanism's demo scenarios, the one whose first 2 s move a joint the most; if none moves
    at least 0.05 rad or m, the first of its other scenarios that does: an animation that plays must
    change the picture. ``scenario_run``: conftest's run_scenario memoised for the session (most demo
    scenarios last at most 2 s: their runs here are the demo command's). The other scenarios are tried
    one at a time, not all run to take the largest motion: rail_vehicle's demo scenarios move
    millimetres, its first other one (static: settling, 0.39 m) is the one that moved most of the
    five, which all took 2 min to run."""
    spec = get(name)
    mech = lz.load(name)

    def motion(sc):
        t_final = min(float(spec.scenario(sc, mech).t_final), 2.0)
        traj = scenario_run(mech, sc, t_final=t_final)
        return float(np.abs(traj.p - traj.p[0]).max()), sc, traj

    demo = list(dict.fromkeys([*spec.demo_scenarios, spec.default_scenario]))
    best, _, traj = max((motion(sc) for sc in demo), key=lambda r: r[0])
    if best > 0.05:
        return mech, traj
    for sc in spec.scenarios:
        if sc not in demo:
            moved, _, traj = motion(sc)
            if moved > 0.05:
                return mech, traj
    pytest.fail(f"no scenario of {name} moves in its first 2 s")


STATS = {}


@pytest.mark.parametrize("name", lz.list_mechanisms())
def test_replay_page_renders_and_plays_offline(browser, name, tmp_path, scenario_run):
    mech, traj = _moving_trajectory(name, scenario_run)
    page_file = tmp_path / f"{name}.html"
    write_replay(traj, page_file, fps=30, mech=mech)
    page = Page(browser, page_file)
    try:
        page.page.wait_for_timeout(800)  # the first frames (SwiftShader renders on the CPU)
        first = page.pixels()
        page.page.wait_for_timeout(1000)
        second = page.pixels()
        # the mechanism's own pixels: hide its node, look again (the background gradient and grid stay)
        page.page.evaluate("viewer.handle_command({type: 'set_property', path: '/meshcat/zoo', "
                           "property: 'visible', value: false})")
        page.page.wait_for_timeout(300)
        hidden = page.pixels()
        caption = page.page.inner_text("#zoo-caption")
        errors, requests = list(page.errors), list(page.requests)
    finally:
        page.close()
    changed = np.abs(second - first).max(axis=2) > 8       # 8/255: above PNG/SwiftShader dithering
    drawn = np.abs(second - hidden).max(axis=2) > 8
    stats = {"pixels": int(first.shape[0] * first.shape[1]), "std": float(first.std()),
             "distinct_colours": int(len(np.unique(first.reshape(-1, 3), axis=0))),
             "mechanism_fraction": float(drawn.mean()), "changed_fraction_1s": float(changed.mean())}
    STATS[name] = stats
    print(f"\n{name}: {json.dumps(stats)}")
    assert errors == [], errors
    assert requests == [page.url], requests          # the page itself and nothing else
    assert stats["std"] > 5 and stats["distinct_colours"] > 50, stats   # not a blank or flat canvas
    assert stats["mechanism_fraction"] > 0.001, stats  # > 170 pixels of the 480x360 canvas are the mechanism
    # the animation moved the picture: SwiftShader renders a still scene identically, so any change
    # is motion; 0.0001 (17 pixels) is a shape's edge moving by a few pixels
    assert stats["changed_fraction_1s"] > 0.0001, stats
    assert f"{name} / {traj.scenario}" in caption and "plays automatically" in caption


PAYLOAD = "</script><script>document.documentElement.className=typeof(1);window.zooInjected=1</script>"
HTML_PAYLOAD = "<svg onload=\"document.documentElement.className='svg';window.zooInjected=2\"></svg>"
FIELDS = ("scenario", "integrator", "coordinate_names", "input_names")


@pytest.fixture(scope="module")
def base_npz(tmp_path_factory):
    traj = lz.run_scenario("rotary_pendulum", "paper_torque_test", t_final=0.3)
    return traj.save(tmp_path_factory.mktemp("npz") / "base.npz")


def test_page_places_its_camera_for_its_window(browser, base_npz, tmp_path):
    """At load the page's JavaScript (``replay.camera.PAGE_FIT_JS``) puts the camera where
    ``fit_distance`` says for the window's aspect (480 x 360 here), not where the commands put it
    (a square window): the camera's position read back from three.js, to 1e-9 relative."""
    from lagrangian_zoo.replay.camera import fit_distance
    page_file = tmp_path / "fit.html"
    write_replay(Trajectory.load(base_npz), page_file, fps=10)
    meta = json.loads(re.search(r"var ZOO_META = (\{.*?\});\n", page_file.read_text()).group(1))["camera"]
    page = Page(browser, page_file)
    try:
        pos = page.page.evaluate('(() => { const p = viewer.scene_tree.find(["Cameras", "default", "rotated", '
                                 '"<object>"]).object.position; return [p.x, p.y, p.z]; })()')
        errors = list(page.errors)
    finally:
        page.close()
    assert errors == [], errors
    expected = fit_distance(meta, VIEW["width"] / VIEW["height"]) * np.asarray(meta["direction"])
    np.testing.assert_allclose(pos, expected, rtol=1e-9)
    assert np.linalg.norm(expected) <= fit_distance(meta, 1.0) * (1 + 1e-12)   # wider than square: never further


def _crafted(base, field, value, path):
    with np.load(base, allow_pickle=False) as z:
        data = {k: z[k] for k in z.files}
    n = len(data[field]) if data[field].ndim else 0
    data[field] = np.array([value] * max(n, 1) if n else value, dtype=str)
    np.savez(path, **data)
    return path


def _injected(browser, page_file):
    page = Page(browser, page_file, canvas=False)
    try:
        page.page.wait_for_timeout(200)  # an onload of an SVG element fires with the load event
        return page.page.evaluate("[document.documentElement.className, window.zooInjected || 0]"), page.errors
    finally:
        page.close()


@pytest.mark.parametrize("field", FIELDS)
def test_no_injected_script_runs(browser, base_npz, tmp_path, field, capsys):
    """The text closes the script block and opens a new one, and carries an SVG element whose
    onload would run if it were parsed as HTML (the caption and title are HTML contexts)."""
    payload = PAYLOAD + HTML_PAYLOAD
    npz = _crafted(base_npz, field, payload, tmp_path / "crafted.npz")
    out = tmp_path / "crafted.html"
    assert main(["replay", str(npz), "-o", str(out)]) == 0, capsys.readouterr().err
    (cls, flag), errors = _injected(browser, out)
    assert (cls, flag) == ("", 0), f"{field}: injected script ran"
    assert errors == []
    value = getattr(Trajectory.load(npz), field)
    assert payload in (value if isinstance(value, list) else [value])  # the text was there, kept as data


def test_positive_control_unescaped_json_would_run(browser, base_npz, tmp_path, monkeypatch):
    """With the old raw json.dumps the issue's payload runs: the browser check above is not vacuous."""
    import lagrangian_zoo.replay as replay
    monkeypatch.setattr(replay, "script_json", lambda obj: json.dumps(obj))
    npz = _crafted(base_npz, "scenario", PAYLOAD, tmp_path / "crafted.npz")
    write_replay(Trajectory.load(npz), tmp_path / "raw.html")
    (cls, flag), _ = _injected(browser, tmp_path / "raw.html")
    assert (cls, flag) == ("number", 1)
