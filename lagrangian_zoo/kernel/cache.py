"""Where the compiled kernel lives and whether it is intact: the cache folder, the library's name (a key
of the source, the pin version and prefix and the flags, no compiler), the compile command and the
JSON manifest (size, SHA-256, compiler) checked before every load."""
from __future__ import annotations

import hashlib
import os
import shutil
import sys
from pathlib import Path

import pinocchio as pin

from ..errors import ZooError

SOURCE = Path(__file__).with_name("rk4_kernel.cpp")
ABI_VERSION = 2
# the compile definitions of the pin wheel's CMake config (pinocchio::pinocchio_headers, _default)
DEFINES = ("BOOST_MPL_LIMIT_LIST_SIZE=30", "BOOST_MPL_LIMIT_VECTOR_SIZE=30", "BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
           "BOOST_FUSION_INVOKE_MAX_ARITY=12", "PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION", "NDEBUG")
FLAGS = ("-O3", "-std=c++17", "-fPIC", "-shared", "-fopenmp")


def cache_dir() -> Path:
    if os.environ.get("LAGRANGIAN_ZOO_CACHE"):
        return Path(os.environ["LAGRANGIAN_ZOO_CACHE"]).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "lagrangian-zoo"


def pin_prefix() -> Path:
    """The install prefix of the pin wheel (its include/pinocchio and lib/libpinocchio_default)."""
    here = Path(pin.__file__).resolve()
    for parent in here.parents:
        if (parent / "include" / "pinocchio").is_dir():
            return parent
    raise ZooError(f"the pin installation at {here.parent} ships no C++ headers (include/pinocchio)")


def _eigen_include(prefix: Path) -> Path:
    for cand in (prefix / "include" / "eigen3", Path(sys.prefix) / "include" / "eigen3", Path("/usr/include/eigen3")):
        if (cand / "Eigen" / "Core").is_file():
            return cand
    raise ZooError("no Eigen headers found (pip install cmeel-eigen, or apt install libeigen3-dev)")


def compiler() -> str:
    cxx = os.environ.get("CXX") or shutil.which("c++") or shutil.which("g++") or shutil.which("clang++")
    if not cxx or not shutil.which(cxx):
        raise ZooError("no C++ compiler found (CXX, c++, g++ or clang++)")
    return cxx


def command(output: Path) -> list[str]:
    prefix = pin_prefix()
    lib = prefix / "lib"
    return ([compiler(), *FLAGS] + [f"-D{d}" for d in DEFINES]
            + ["-I", str(prefix / "include"), "-I", str(_eigen_include(prefix)), str(SOURCE), "-o", str(output),
               f"-L{lib}", "-lpinocchio_default", f"-Wl,-rpath,{lib}"])


def library_path() -> Path:
    """The cached library's path. Its key (source, pin version and prefix, flags, platform) needs no
    compiler, so a built kernel is found on a machine whose compiler is gone; the compiler that built
    it is recorded in the manifest beside it (``manifest_path``)."""
    prefix = str(pin_prefix())
    key = hashlib.sha256("\n".join([SOURCE.read_text(), pin.__version__, prefix, str(ABI_VERSION),
                                    " ".join(FLAGS + DEFINES), sys.platform]).encode()).hexdigest()[:16]
    # one name per pin installation (each virtual environment links its own libpinocchio_default)
    return cache_dir() / f"lz_rk4_{_short_hash(prefix)}_{key}.so"


def _short_hash(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()[:8]


def manifest_path(path: Path) -> Path:
    """The JSON beside a built library: its size, SHA-256, compiler and build time."""
    return path.with_suffix(".json")


def _lock_path(path: Path) -> Path:
    """One lock per cache key: builds of other keys (other environments, sources) never queue here."""
    return path.with_name(f".{path.stem}.lock")


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def verify(path: Path) -> str | None:
    """None when the library at ``path`` is the one its manifest describes (size and SHA-256), else
    why not. Checked before every load: ``dlopen`` of a truncated library dies of SIGBUS."""
    import json
    if not path.is_file():
        return f"no library at {path}"
    try:
        info = json.loads(manifest_path(path).read_text())
        size, digest = int(info["size"]), str(info["sha256"])
    except (OSError, ValueError, KeyError, TypeError):
        return f"the library {path.name} has no readable manifest {manifest_path(path).name}"
    actual = path.stat().st_size
    if actual != size:
        return f"the library {path.name} has {actual} bytes, its manifest says {size} (damaged)"
    if _sha256(path) != digest:
        return f"the library {path.name} does not match the SHA-256 of its manifest (damaged)"
    return None
