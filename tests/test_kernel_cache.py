"""The kernel cache's key sees every edit, so no compiled kernel outlives its source."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numba
import pytest

import keepout
from keepout import kernel_cache
from keepout.control import errt

VERSIONS = {"python": "3.11", "numba": "0.60", "llvmlite": "0.43", "mujoco": "3.2"}


@pytest.fixture
def two_trees(tmp_path: Path) -> tuple[Path, Path]:
    """Two copies of the package's sources, without caches."""
    trees = []
    for name in ("a", "b"):
        tree = tmp_path / name / "keepout"
        skip = shutil.ignore_patterns("__pycache__")
        shutil.copytree(kernel_cache.PACKAGE_ROOT, tree, ignore=skip)
        trees.append(tree)
    return trees[0], trees[1]


def test_copies_of_one_tree_share_a_key(two_trees):
    a, b = two_trees
    assert kernel_cache.source_key(a, VERSIONS) == kernel_cache.source_key(b, VERSIONS)


def test_an_edit_to_a_kernel_called_from_another_file_changes_the_key(two_trees):
    """ERRT's ``segment_free`` is called by the agent's frame in agent.py (numba issue 1833)."""
    a, b = two_trees
    source = b / "control" / "errt.py"
    text = source.read_text()
    assert "def segment_free(" in text
    source.write_text(text.replace("def segment_free(", "def segment_free(  ", 1))
    assert kernel_cache.source_key(a, VERSIONS) != kernel_cache.source_key(b, VERSIONS)


def test_the_built_bridge_and_the_toolchain_are_in_the_key_and_other_files_are_not(two_trees):
    a, b = two_trees
    before = kernel_cache.source_key(a, VERSIONS)
    assert before != kernel_cache.source_key(a, {**VERSIONS, "numba": "0.61"})
    (a / "control" / "_ruckig.cpython-311-x86_64-linux-gnu.so").write_bytes(b"rebuilt")
    assert kernel_cache.source_key(a, VERSIONS) != before
    key_b = kernel_cache.source_key(b, VERSIONS)
    (b / "more-notes.txt").write_text("still not a source")
    assert kernel_cache.source_key(b, VERSIONS) == key_b


def test_kernels_are_cached_in_the_keyed_folder():
    folder = keepout.KERNEL_CACHE
    assert folder.name == kernel_cache.source_key()
    assert numba.config.CACHE_DIR == str(folder)
    assert Path(errt.segment_free._cache._cache_path).is_relative_to(folder)


def test_a_child_process_computes_its_own_key(tmp_path: Path):
    """A child inherits the parent's folder through the environment but keys it afresh."""
    env = {**os.environ, "KEEPOUT_KERNEL_CACHE": str(tmp_path)}
    env.pop("NUMBA_CACHE_DIR", None)
    env.pop("KEEPOUT_KERNEL_DIR", None)
    script = "import keepout, os; print(keepout.KERNEL_CACHE); print(os.environ['NUMBA_CACHE_DIR'])"
    first = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True,
                           text=True, check=True).stdout.split()
    assert Path(first[0]).parent == tmp_path and first[0] == first[1]
    inherited = {**env, "NUMBA_CACHE_DIR": first[0], "KEEPOUT_KERNEL_DIR": first[0],
                 "KEEPOUT_KERNEL_BASE": str(tmp_path)}
    second = subprocess.run([sys.executable, "-c", script], env=inherited, capture_output=True,
                            text=True, check=True).stdout.split()
    assert second == first  # same tree: same folder, not a folder nested in the parent's


def test_a_user_cache_dir_is_the_base_and_old_keys_are_pruned(tmp_path: Path):
    for i in range(kernel_cache.KEEP + 3):
        old = tmp_path / f"old{i}"
        old.mkdir()
        os.utime(old, (i, i))
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_CACHE", "KEEPOUT_"))}
    env["NUMBA_CACHE_DIR"] = str(tmp_path)
    out = subprocess.run([sys.executable, "-c", "import keepout; print(keepout.KERNEL_CACHE)"],
                         env=env, capture_output=True, text=True, check=True).stdout.strip()
    assert Path(out).parent == tmp_path
    left = sorted(p.name for p in tmp_path.iterdir() if p.name.startswith("old"))
    assert left == sorted(f"old{i}" for i in range(3, kernel_cache.KEEP + 3))
