"""Bad inputs: the exception types, and the messages the CLI prints."""

import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import centrist
from conftest import FAST, synthetic_scene


@pytest.fixture(scope="module")
def model(dataset):
    _, _, images, labels = dataset
    return centrist.train_images(images, labels, **FAST)


@pytest.mark.parametrize(
    "image, error, message",
    [
        (np.zeros((30, 30), np.int64), TypeError, "images\\[0\\]: unsupported dtype int64"),
        (np.zeros((30, 30), bool), TypeError, "unsupported dtype bool"),
        ([[1, 2], [3, 4]], TypeError, "images\\[0\\]: expected a NumPy array .* got list"),
        (np.zeros((0, 30), np.uint8), ValueError, "images\\[0\\]: empty image \\(shape \\(0, 30\\)\\)"),
        (np.zeros(30, np.uint8), ValueError, "expected a 2-D .* got shape \\(30,\\)"),
        (np.zeros((30, 30, 5), np.uint8), ValueError, "5 channels \\(expected 1 gray, 3 RGB or 4 RGBA\\)"),
        (np.zeros((10, 40), np.uint8), centrist.InputError, "images\\[0\\]: image is 40x10, smaller than the minimum 18x18"),
        (np.full((30, 30), np.nan, np.float32), ValueError, "contains NaN or infinity"),
    ],
)
def test_bad_images(model, image, error, message):
    with pytest.raises(error, match=message):
        model.predict([image])


def test_bad_collections(model):
    with pytest.raises(TypeError, match="expected a sequence of images, got a string"):
        model.predict("beach.jpg")
    with pytest.raises(TypeError, match="expected a sequence of images, got int"):
        model.predict(3)
    with pytest.raises(ValueError, match="^image: image is 12x12, smaller than the minimum 18x18"):
        model.predict(np.zeros((12, 12), np.uint8))
    with pytest.raises(ValueError, match="image 12x12 is smaller than one 16x16 patch"):
        centrist.dense_centrist(np.zeros((12, 12), np.uint8))
    with pytest.raises(ValueError, match="census_transform: image must be at least 3x3, got 2x2"):
        centrist.census_transform(np.zeros((2, 2), np.uint8))


def cli_error(cli, *args):
    """The message `centrist` prints for an error (after "centrist: error: ")."""
    result = cli(*args, check=False)
    assert result.returncode == 1, result.stderr
    line = result.stderr.strip().splitlines()[-1]
    assert line.startswith("centrist: error: "), line
    return line[len("centrist: error: ") :]


def test_missing_files(cli, tmp_path):
    missing = tmp_path / "none.cnt"
    with pytest.raises(FileNotFoundError) as e:
        centrist.Model.load(missing)
    assert str(e.value) == cli_error(cli, "predict", "--model", missing, tmp_path)
    with pytest.raises(FileNotFoundError, match="none.png: no such file"):
        centrist.load_gray(tmp_path / "none.png")
    with pytest.raises(FileNotFoundError) as e:
        centrist.train(tmp_path / "nodata")
    assert str(e.value) == cli_error(cli, "train", "--data", tmp_path / "nodata", "--out", tmp_path / "m.cnt")
    with pytest.raises(FileNotFoundError, match="no such file"):
        centrist.Codebook.load(missing)


def test_corrupt_and_foreign_model_files(cli, model, tmp_path):
    good = model.to_bytes()
    cases = {
        "truncated.cnt": good[: len(good) // 2],
        "flipped.cnt": good[:100] + bytes([good[100] ^ 1]) + good[101:],
        "empty.cnt": b"",
        "text.cnt": b"not a model at all, just some text of a reasonable length....................",
    }
    for name, data in cases.items():
        path = tmp_path / name
        path.write_bytes(data)
        with pytest.raises(centrist.ModelFileError) as e:
            centrist.Model.load(path)
        assert isinstance(e.value, OSError) and isinstance(e.value, ValueError)
        assert str(e.value) == cli_error(cli, "predict", "--model", path, tmp_path), name
    with pytest.raises(centrist.ModelFileError, match="<pickle>: truncated file"):
        centrist.Model.from_bytes(good[:-10], "<pickle>")
    model.bow.codebook.save(tmp_path / "words.cnt")
    with pytest.raises(centrist.ModelFileError, match="is a 'codebook' file, expected a 'model' file"):
        centrist.Model.load(tmp_path / "words.cnt")


def test_unreadable_images_and_datasets(cli, dataset, tmp_path):
    bad = tmp_path / "bad.png"
    bad.write_bytes(b"\x89PNG\r\n\x1a\n" + b"\0" * 40)
    with pytest.raises(centrist.InputError, match="bad.png: not a decodable image") as e:
        centrist.load_gray(bad)
    assert isinstance(e.value, OSError) and isinstance(e.value, ValueError)
    one_class = tmp_path / "one"
    (one_class / "only").mkdir(parents=True)
    np.save(one_class / "only" / "x.npy", np.zeros(3))
    with pytest.raises(centrist.InputError) as e:
        centrist.train(one_class)
    assert str(e.value) == cli_error(cli, "train", "--data", one_class, "--out", tmp_path / "m.cnt")


def test_bad_options(dataset):
    root, _, images, labels = dataset
    with pytest.raises(TypeError, match="unexpected option 'wrods'"):
        centrist.train(root, wrods=8)
    with pytest.raises(TypeError, match="option words: expected an int, got '8'"):
        centrist.train_images(images, labels, words="8")
    with pytest.raises(TypeError, match="option mirror: expected a bool"):
        centrist.train_images(images, labels, mirror=1)
    with pytest.raises(ValueError, match="encoder"):
        centrist.train_images(images, labels, encoder="sift")
    with pytest.raises(ValueError, match="--C: expected a number in \\[1e-9, 1e9\\] or auto, got '-1.0'"):
        centrist.train_images(images, labels, C=-1)
    with pytest.raises(ValueError, match="--svm-probability on: the classifier is hik-svm"):
        centrist.train_images(images, labels, svm_probability=True)
    with pytest.raises(ValueError, match="3 images but 2 labels"):
        centrist.train_images(images[:3], labels[:2], ["a", "b", "c"])
    with pytest.raises(ValueError, match="load_images: label 5 of image 1 is not in \\[0, 3\\)"):
        centrist.train_images(images[:3], [0, 5, 1], ["a", "b", "c"])
    with pytest.raises(ValueError, match="c: class has no readable image \\(0 images"):
        centrist.train_images(images[:2], [0, 1], ["a", "b", "c"])
    with pytest.raises(ValueError, match="image 1: image is 40x12, smaller than the minimum 18x18"):
        centrist.train_images([images[0], np.zeros((12, 40), np.uint8)] + images[2:], labels, **FAST)
    with pytest.raises(ValueError, match="image size"):
        centrist.train_images(images, labels, image_size="huge")
    with pytest.raises(TypeError, match="option image_size: expected a side in pixels, 'auto' or 'native'"):
        centrist.train_images(images, labels, image_size=48.5)
    with pytest.raises(ValueError, match="at least two classes"):
        centrist.train_images(images[:2], [0, 0], **FAST)


INTERRUPTED_CHILD = textwrap.dedent(
    """
    import sys, time, numpy as np, centrist
    rng = np.random.default_rng(0)
    images = [rng.integers(0, 256, (480, 640), dtype=np.uint8) for _ in range(24)]
    print("training", flush=True)
    start = time.monotonic()
    try:
        centrist.Codebook.train(images, words=2000, sample=1.0, max_iterations=1000, tolerance=0.0)
    except KeyboardInterrupt:
        print("interrupted after %.1f s" % (time.monotonic() - start), flush=True)
        sys.exit(3)
    print("finished after %.1f s" % (time.monotonic() - start), flush=True)
    """
)


def test_ctrl_c_stops_a_long_call():
    # k-means of 2000 words on 170k patches runs for minutes; SIGINT must end
    # it within a k-means iteration, not when the call returns.
    child = subprocess.Popen([sys.executable, "-c", INTERRUPTED_CHILD], stdout=subprocess.PIPE, text=True,
                             env=dict(os.environ))
    assert child.stdout.readline().strip() == "training"
    time.sleep(2.0)
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=60)
    latency = time.monotonic() - sent
    assert child.returncode == 3, out
    assert out.startswith("interrupted"), out
    assert latency < 15, f"stopped {latency:.1f} s after SIGINT"
