"""The URDF validation memo (lagrangian_zoo.validation.validate_urdf_text): a text yourdfpy has
accepted once is not parsed again, and that memo never lets a different or rejected text through."""
import subprocess
import sys

import pytest

import lagrangian_zoo as lz
from lagrangian_zoo.errors import ModelError
from lagrangian_zoo.validation import validate_urdf_text, validated_dir


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("LAGRANGIAN_ZOO_CACHE", str(tmp_path))
    return tmp_path


def _broken(urdf: str) -> str:
    """The same URDF with one joint of a type URDF does not have (yourdfpy's strict check refuses it)."""
    assert 'type="revolute"' in urdf or 'type="continuous"' in urdf
    return urdf.replace('type="continuous"', 'type="swivel"', 1) if 'type="continuous"' in urdf \
        else urdf.replace('type="revolute"', 'type="swivel"', 1)


def test_an_accepted_text_is_remembered_and_a_rejected_one_never(cache):
    urdf = lz.load("rotary_pendulum").urdf
    assert validated_dir() == cache / "validated-urdf"
    validate_urdf_text(urdf, "rotary_pendulum")
    assert len(list(validated_dir().iterdir())) == 1
    bad = _broken(urdf)
    for _ in range(2):  # the memo of the good text, same name, does not pass the bad one; nor does a first refusal
        with pytest.raises(ModelError, match="rotary_pendulum"):
            validate_urdf_text(bad, "rotary_pendulum")
    assert len(list(validated_dir().iterdir())) == 1


def test_a_remembered_text_does_not_import_yourdfpy(cache):
    """The point of the memo: `lagrangian-zoo urdf NAME` the second time imports neither yourdfpy nor
    trimesh (its import was ~1 s of the command's 1.3 s CPU)."""
    code = ("import sys, lagrangian_zoo as lz; lz.load('twip'); "
            "print(sorted(m for m in ('yourdfpy', 'trimesh') if m in sys.modules))")
    first, second = (subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                                    env={**__import__("os").environ, "LAGRANGIAN_ZOO_CACHE": str(cache)}).stdout
                     for _ in range(2))
    assert first.strip() == "['trimesh', 'yourdfpy']"   # validated the first time
    assert second.strip() == "[]"
