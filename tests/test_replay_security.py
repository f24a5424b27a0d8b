"""Text from a trajectory file never reaches the replay page unescaped; pickles are never loaded.

The browser half (an injected script does not run in headless Chromium) is tests/test_browser.py;
these tests check the page text itself and the refusals that keep a crafted file off the page.
"""
import html
import json
import re

import numpy as np
import pytest

import lagrangian_zoo as lz
from lagrangian_zoo.errors import ParameterError, TrajectoryFileError, UnknownNameError, ZooError
from lagrangian_zoo.replay import replay_html, script_json, write_replay
from lagrangian_zoo.trajectory import Trajectory

PAYLOAD = "</script><script>document.documentElement.className=typeof(1)</script><!--&amp;"


@pytest.fixture(scope="module")
def short():
    return lz.run_scenario("rotary_pendulum", "paper_torque_test", t_final=0.2)


def _scripts(page):
    return re.findall(r"<script>(.*?)</script>", page, re.S)


def _meta(page):
    return json.loads(re.search(r"var ZOO_META = (\{.*?\});\n", page).group(1))


def test_script_json_has_no_markup_characters_and_reads_back():
    obj = {"a": PAYLOAD, "b": ["<!--", "-->", "\u2028\u2029"], "c": 1.5}
    text = script_json(obj)
    assert not set("<>&") & set(text) and "\u2028" not in text and "\u2029" not in text
    assert json.loads(text) == obj  # \u003c is '<' to JSON (and to JavaScript)
    with pytest.raises(ValueError):
        script_json({"x": float("nan")})


@pytest.mark.parametrize("field", ["scenario", "integrator", "coordinate_names", "input_names"])
def test_file_text_is_escaped_in_every_context(short, field, tmp_path):
    value = [PAYLOAD, PAYLOAD] if field.endswith("_names") else PAYLOAD
    path = short.save(tmp_path / "t.npz")
    with np.load(path, allow_pickle=False) as z:
        data = {k: z[k] for k in z.files}
    data[field] = np.array(value, dtype=str)
    np.savez(path, **data)
    traj = Trajectory.load(path)  # the crafted file is otherwise valid: it reaches the page
    page = replay_html(traj, fps=5)
    # exactly the page's own <script> blocks: meshcat's, and ours
    assert page.count("<script>") == 2 and page.count("</script>") == 2
    assert "<script>document" not in page and "<!--" not in page
    meta = _meta(page)
    assert meta[field] == value  # the text is kept, as data
    caption = re.search(r'<div id="zoo-caption">(.*?)</div>', page, re.S).group(1)
    title = re.search(r"<title>(.*?)</title>", page, re.S).group(1)
    assert "<" not in caption and "<" not in title
    if field == "scenario":
        assert PAYLOAD in html.unescape(caption) and PAYLOAD in html.unescape(title)


def test_fields_that_name_the_model_are_refused_before_any_page(short, tmp_path):
    base = short.save(tmp_path / "t.npz")
    with np.load(base, allow_pickle=False) as z:
        good = {k: z[k] for k in z.files}
    cases = {
        "mechanism": (np.array(PAYLOAD), UnknownNameError, "unknown mechanism"),
        "variant": (np.array(PAYLOAD), UnknownNameError, "unknown variant"),
        "joint_names": (np.array(["joint1", "joint2", PAYLOAD]), ZooError, "not those of rotary_pendulum"),
        "params": (np.array(json.dumps({"m3": PAYLOAD})), ParameterError, "is not a number"),
    }
    for field, (value, error, pattern) in cases.items():
        data = dict(good, **{field: value})
        path = tmp_path / f"{field}.npz"
        np.savez(path, **data)
        out = tmp_path / f"{field}.html"
        with pytest.raises(error, match=pattern):
            write_replay(Trajectory.load(path), out)
        assert not out.exists()
    # a parameter name that is not the mechanism's is not a value of it: it never reaches the page
    data = dict(good, params=np.array(json.dumps({**short.params, PAYLOAD: 1.0})))
    np.savez(tmp_path / "extra.npz", **data)
    page = replay_html(Trajectory.load(tmp_path / "extra.npz"), fps=5)
    assert "document.documentElement" not in page


def test_other_mechanism_or_joint_names_are_clear_errors(short, tmp_path):
    path = short.save(tmp_path / "t.npz")
    with np.load(path, allow_pickle=False) as z:
        data = {k: z[k] for k in z.files}
    np.savez(tmp_path / "renamed.npz", **dict(data, joint_names=np.array(["a", "b", "c"])))
    with pytest.raises(ZooError, match=r"joints \['a', 'b', 'c'\] are not those of rotary_pendulum"):
        replay_html(Trajectory.load(tmp_path / "renamed.npz"))
    np.savez(tmp_path / "numbers.npz", **dict(data, scenario=np.array([1.0, 2.0])))
    with pytest.raises(TrajectoryFileError, match="field 'scenario' must be one string"):
        Trajectory.load(tmp_path / "numbers.npz")
    np.savez(tmp_path / "nested.npz", **dict(data, joint_names=np.array([["joint1"], ["joint2"]])))
    with pytest.raises(TrajectoryFileError, match="'joint_names' must be a 1-D array of strings"):
        Trajectory.load(tmp_path / "nested.npz")


class _Exploit:
    """Unpickling this would create a file: the proof that a pickle was loaded."""
    marker = None

    def __reduce__(self):
        return (open, (str(self.marker), "w"))


def test_pickles_in_a_trajectory_are_never_loaded(short, tmp_path):
    path = short.save(tmp_path / "t.npz")
    with np.load(path, allow_pickle=False) as z:
        data = {k: z[k] for k in z.files}
    _Exploit.marker = tmp_path / "pwned"
    for field in ("scenario", "params", "t"):
        bad = np.empty(1, dtype=object)
        bad[0] = _Exploit()
        np.savez(tmp_path / "evil.npz", **dict(data, **{field: bad}))
        with pytest.raises(TrajectoryFileError, match="pickled objects are never loaded"):
            Trajectory.load(tmp_path / "evil.npz")
        assert not _Exploit.marker.exists()
