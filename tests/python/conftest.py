"""Shared fixtures of the Python tests: generated images and datasets (PGM /
PPM files written here, so that no image library is needed), the built
`centrist` program and the 15-scene folder.

ctest sets PYTHONPATH to the build tree's package, CENTRIST_CLI to the built
program, CENTRIST_SCENE15_DEFAULT (CENTRIST_SCENE15 overrides it, as for the
C++ tests) and CENTRIST_EXAMPLES; tests that need what is missing skip with a
message.
"""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

# Small and fast: 16 px patches every 8 px on 64 x 72 images give 42 patches
# per image; 8 codewords.
FAST = {"words": 8}
CLASSES = ("checks", "horizontal", "vertical")


def synthetic_scene(kind, rows=64, cols=72, seed=0):
    """A textured uint8 scene whose texture depends on its class `kind`
    (0 checkerboard, 1 horizontal stripes, 2 vertical stripes, 3 blobs),
    varied by seed (period, phase, noise)."""
    rng = np.random.default_rng(seed * 31 + kind)
    y, x = np.mgrid[0:rows, 0:cols]
    period = int(rng.integers(5, 9))
    phase = int(rng.integers(0, period))
    if kind == 0:
        base = (((x + phase) // period + (y // period)) % 2) * 150 + 50
    elif kind == 1:
        base = ((y + phase) % period < period // 2) * 160 + 40
    elif kind == 2:
        base = ((x + phase) % period < period // 2) * 160 + 40
    else:
        cy, cx = rng.integers(0, rows, 6), rng.integers(0, cols, 6)
        d = np.min([(y - a) ** 2 + (x - b) ** 2 for a, b in zip(cy, cx)], axis=0)
        base = np.where(d < 60, 200, 60)
    noise = rng.integers(-20, 21, size=(rows, cols))
    return np.clip(base + noise, 0, 255).astype(np.uint8)


def colour_scene(kind, rows=64, cols=72, seed=0):
    """An RGB uint8 version: the gray scene with a colour cast per channel."""
    g = synthetic_scene(kind, rows, cols, seed).astype(np.int32)
    rgb = np.stack([g, (g * 3) // 4 + 30, 255 - g // 2], axis=2)
    return np.clip(rgb, 0, 255).astype(np.uint8)


def write_pnm(path, image):
    """Binary PGM (H x W) or PPM (H x W x 3, RGB); uint8 or uint16 (big-endian, as the format says)."""
    image = np.asarray(image)
    magic = b"P5" if image.ndim == 2 else b"P6"
    maxval = 255 if image.dtype == np.uint8 else 65535
    data = image.astype(">u2").tobytes() if maxval == 65535 else image.tobytes()
    path = pathlib.Path(path)
    path.write_bytes(b"%s\n%d %d\n%d\n" % (magic, image.shape[1], image.shape[0], maxval) + data)
    return path


def write_dataset(root, per_class=6, classes=CLASSES, colour=False, rows=64, cols=72):
    """A class-per-folder dataset; returns (files, images, labels) in the
    dataset's order (classes sorted, files sorted by name)."""
    files, images, labels = [], [], []
    for label, name in enumerate(sorted(classes)):
        (root / name).mkdir(parents=True, exist_ok=True)
        kind = CLASSES.index(name) if name in CLASSES else label
        for i in range(per_class):
            image = (colour_scene if colour else synthetic_scene)(kind, rows, cols, seed=100 * label + i)
            files.append(write_pnm(root / name / ("img%02d.%s" % (i, "ppm" if colour else "pgm")), image))
            images.append(image)
            labels.append(label)
    return files, images, np.array(labels)


@pytest.fixture(scope="session")
def dataset(tmp_path_factory):
    """3 classes x 6 gray PGM images: (root, files, images, labels)."""
    root = tmp_path_factory.mktemp("data")
    files, images, labels = write_dataset(root)
    return root, files, images, labels


@pytest.fixture(scope="session")
def cli():
    """Runs the built `centrist` program: cli("predict", "--model", m, ...) -> CompletedProcess."""
    program = os.environ.get("CENTRIST_CLI")
    if not program or not os.path.exists(program):
        pytest.skip("the centrist program was not found (set CENTRIST_CLI; ctest does)")

    def run(*args, check=True):
        result = subprocess.run([program, *map(str, args)], capture_output=True, text=True)
        if check and result.returncode != 0:
            raise AssertionError(f"centrist {' '.join(map(str, args))} failed ({result.returncode}): {result.stderr}")
        return result

    return run


def cli_scores(cli, model_file, files, classes):
    """Scores of each file from `centrist predict --format json --top <classes>`, in class-name order."""
    import centrist

    names = centrist.Model.load(model_file).class_names
    out = cli("predict", "--model", model_file, "--format", "json", "--top", classes, *files).stdout
    rows = []
    for line in out.splitlines():
        top = {t["class"]: t["score"] for t in json.loads(line)["top"]}
        rows.append([top[n] for n in names])
    return np.array(rows, dtype=np.float32)


@pytest.fixture(scope="session")
def scene15():
    """The 15-scene folder, or skip."""
    default = os.environ.get("CENTRIST_SCENE15_DEFAULT", "../shared/datasets/scene15")
    path = pathlib.Path(os.environ.get("CENTRIST_SCENE15") or default)
    if not (path / "MITcoast").is_dir():
        pytest.skip("15-scene dataset not found (set CENTRIST_SCENE15 or place it at ../shared/datasets/scene15)")
    return path
