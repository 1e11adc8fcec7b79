"""`cmake --install` puts a working package into the interpreter's
site-packages layout under the prefix (here a temporary one)."""

import os
import pathlib
import subprocess
import sys

import pytest


def test_installed_package_imports_and_predicts(tmp_path):
    build, cmake = os.environ.get("CENTRIST_BUILD_DIR"), os.environ.get("CENTRIST_CMAKE")
    if not build or not cmake:
        pytest.skip("needs CENTRIST_BUILD_DIR and CENTRIST_CMAKE (ctest sets them)")
    subprocess.run([cmake, "--install", build, "--prefix", str(tmp_path), "--component", "python"], check=True,
                   capture_output=True)
    site = pathlib.Path(os.environ["CENTRIST_PYTHON_INSTALL_DIR"])
    site = site if site.is_absolute() else tmp_path / site
    installed = sorted(p.name for p in (site / "centrist").iterdir())
    assert installed[0] == "__init__.py" and installed[1].startswith("_centrist.") and installed[2] == "sklearn.py"
    script = (
        "import centrist, centrist.sklearn, numpy as np; "
        "print(centrist.__file__); "
        "print(centrist.census_transform(np.array([[32, 64, 96], [32, 64, 96], [32, 32, 96]], np.uint8))[0, 0])"
    )
    env = dict(os.environ, PYTHONPATH=str(site))
    out = subprocess.run([sys.executable, "-c", script], check=True, capture_output=True, text=True, env=env).stdout
    where, value = out.split()
    assert pathlib.Path(where).is_relative_to(tmp_path) and value == "214"
