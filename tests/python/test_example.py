"""examples/python/scene15.py (README "From Python") runs: on generated
images, and in a reduced form on 15-scene when it is there."""

import os
import pathlib
import re
import subprocess
import sys

import pytest

import centrist
from conftest import write_dataset

EXAMPLE = pathlib.Path(os.environ.get("CENTRIST_EXAMPLES", pathlib.Path(__file__).parents[2] / "examples" / "python"))


def run_example(tmp_path, *args):
    script = EXAMPLE / "scene15.py"
    if not script.exists():
        pytest.skip(f"{script} not found (set CENTRIST_EXAMPLES)")
    out = tmp_path / "scene.cnt"
    result = subprocess.run([sys.executable, str(script), "--out", str(out), *map(str, args)], capture_output=True,
                            text=True, env=dict(os.environ), timeout=600)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert re.fullmatch(r"\d+-fold cross-validation: \d+\.\d\d \+- \d+\.\d\d%", lines[0]), lines
    accuracy = re.fullmatch(r"(\d+) test images: (\d+\.\d\d)%", lines[1])
    assert accuracy, lines
    return centrist.Model.load(out), int(accuracy.group(1)), float(accuracy.group(2))


def test_example_on_generated_images(tmp_path):
    write_dataset(tmp_path / "data", per_class=8)
    model, tested, accuracy = run_example(tmp_path, "--data", tmp_path / "data", "--per-class", 5, "--folds", 2,
                                          "--words", 8)
    assert tested == 9 and accuracy > 80 and model.class_names == ["checks", "horizontal", "vertical"]


def test_example_on_15_scene_reduced(tmp_path, scene15):
    model, tested, accuracy = run_example(tmp_path, "--data", scene15, "--per-class", 10, "--folds", 2,
                                          "--words", 30)
    assert tested == 4485 - 150 and model.num_classes == 15
    assert accuracy > 30  # 10 images per class: far above chance (6.7%), far below the full run
