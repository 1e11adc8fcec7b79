"""Models from Python: the same results as the CLI, round trips, batches."""

import pickle

import numpy as np
import pytest

import centrist
from conftest import FAST, cli_scores, colour_scene, synthetic_scene, write_dataset, write_pnm


@pytest.fixture(scope="module")
def cli_model(cli, dataset, tmp_path_factory):
    """A model trained by `centrist train` on the generated dataset."""
    root = dataset[0]
    out = tmp_path_factory.mktemp("cli") / "bow.cnt"
    cli("train", "--data", root, "--out", out, "--words", 8, "--quiet")
    return out


def test_predictions_equal_the_clis(cli, cli_model, dataset):
    _, files, images, labels = dataset
    model = centrist.Model.load(cli_model)
    expected = cli_scores(cli, cli_model, files, model.num_classes)
    np.testing.assert_array_equal(model.decision_function(images), expected)
    np.testing.assert_array_equal(model.decision_function([centrist.load_gray(f) for f in files]), expected)
    assert model.predict(images) == [model.class_names[i] for i in expected.argmax(axis=1)]
    np.testing.assert_array_equal(model.predict_labels(images), expected.argmax(axis=1))
    assert (model.predict_labels(images) == labels).mean() > 0.9  # the textures are easy


def test_colour_images_equal_the_clis_on_the_same_pixels(cli, cli_model, tmp_path):
    model = centrist.Model.load(cli_model)
    rgb = [colour_scene(k, 50, 60, seed=40 + k) for k in range(3)]
    files = [write_pnm(tmp_path / f"c{k}.ppm", im) for k, im in enumerate(rgb)]
    np.testing.assert_array_equal(model.decision_function(rgb), cli_scores(cli, cli_model, files, 3))


def test_train_equals_cli_train(cli, cli_model, dataset):
    root, _, images, _ = dataset
    model = centrist.train(root, **FAST)
    np.testing.assert_array_equal(model.decision_function(images), centrist.Model.load(cli_model).decision_function(images))
    assert model.provenance["training_images"] == len(images)
    assert model.encoder == "bow" and model.classifier == "hik-svm" and model.feature_dimension == 8 * 31


def test_train_options_mean_the_cli_flags(cli, dataset, tmp_path):
    root, _, images, _ = dataset
    out = tmp_path / "pact.cnt"
    cli("train", "--data", root, "--out", out, "--encoder", "pact", "--levels", 1, "--no-mirror", "--C", 2,
        "--train-per-class", 4, "--seed", 3, "--image-size", 48, "--quiet")
    model = centrist.train(root, encoder="pact", levels=1, mirror=False, C=2, train_per_class=4, seed=3, image_size=48)
    np.testing.assert_array_equal(model.decision_function(images), centrist.Model.load(out).decision_function(images))
    assert model.provenance["training_images"] == 12 and model.provenance["train_per_class"] == 4
    assert model.resolution == 48


def test_train_images_equals_train_on_the_files(dataset):
    root, _, images, labels = dataset
    from_files = centrist.train(root, **FAST)
    names = from_files.class_names
    from_arrays = centrist.train_images(images, labels, names, **FAST)
    assert from_arrays.class_names == names
    np.testing.assert_array_equal(from_arrays.decision_function(images), from_files.decision_function(images))
    default_names = centrist.train_images(images, labels, **FAST)
    assert default_names.class_names == ["0", "1", "2"]


@pytest.fixture(scope="module")
def model(dataset):
    _, _, images, labels = dataset
    return centrist.train_images(images, labels, ["checks", "horizontal", "vertical"], **FAST)


def test_augment_scales_train_on_shrunk_copies(dataset):
    _, _, images, labels = dataset
    assert centrist.train_options()["augment_scales"] is None
    plain = centrist.train_images(images, labels, **FAST)
    multi = centrist.train_images(images, labels, augment_scales=[0.5, 0.75], **FAST)
    assert multi.provenance["augment_scales"] == [0.5, 0.75] and plain.provenance["augment_scales"] == []
    assert not np.array_equal(multi.decision_function(images), plain.decision_function(images))
    assert centrist.train_images(images, labels, augment_scales=np.array([0.5]), **FAST).provenance["augment_scales"] == [0.5]
    with pytest.raises(ValueError, match="augment scale"):
        centrist.train_images(images, labels, augment_scales=[1.5], **FAST)
    with pytest.raises(TypeError, match="augment_scales"):
        centrist.train_images(images, labels, augment_scales="0.5", **FAST)


def test_save_load_bytes_and_pickle_round_trips(model, dataset, tmp_path):
    images = dataset[2]
    scores = model.decision_function(images)
    model.save(tmp_path / "m.cnt")
    loaded = centrist.Model.load(tmp_path / "m.cnt")
    assert (tmp_path / "m.cnt").read_bytes() == model.to_bytes()
    assert loaded.to_bytes() == model.to_bytes()
    from_bytes = centrist.Model.from_bytes(model.to_bytes())
    unpickled = pickle.loads(pickle.dumps(model))
    text = centrist.Model.from_bytes(model.to_bytes(archive="text"))
    for other in (loaded, from_bytes, unpickled, text):
        np.testing.assert_array_equal(other.decision_function(images), scores)
        assert other.class_names == model.class_names
    assert loaded.provenance == model.provenance


def test_batches_single_images_and_layouts(model, dataset):
    images = dataset[2]
    batch = model.decision_function(images)
    assert batch.shape == (len(images), 3) and batch.dtype == np.float32
    np.testing.assert_array_equal(model.decision_function(images[4]), batch[4])
    assert model.predict(images[4]) == model.predict(images)[4]
    assert model.predict_labels(images[4]) == model.predict_labels(images)[4]
    np.testing.assert_array_equal(model.decision_function(np.stack(images)), batch)  # N x H x W
    np.testing.assert_array_equal(model.decision_function(tuple(images)), batch)
    as_objects = np.empty(len(images), dtype=object)
    as_objects[:] = images
    np.testing.assert_array_equal(model.decision_function(as_objects), batch)
    np.testing.assert_array_equal(model.decision_function([im.astype(np.uint16) * 257 for im in images]), batch)
    np.testing.assert_array_equal(model.decision_function([im.astype(np.float32) / 255 for im in images]), batch)
    assert model.predict([]) == [] and model.decision_function([]).shape == (0, 3)
    wide = synthetic_scene(1, 64, 200, seed=3)
    np.testing.assert_array_equal(model.decision_function(wide[:, 50:122]), model.decision_function(wide[:, 50:122].copy()))


def test_features_are_the_encoders(model, dataset):
    images = dataset[2]
    f = model.features(images)
    assert f.shape == (len(images), model.feature_dimension) and f.dtype == np.float32
    np.testing.assert_array_equal(model.bow.encode(images), f)
    np.testing.assert_array_equal(model.features(images[2]), f[2])
    assert model.pact is None and model.bow.codebook.words == 8


def test_probability_output_only_where_the_model_has_it(model, dataset):
    _, _, images, labels = dataset
    assert not model.has_probability and not hasattr(model, "predict_proba")
    with pytest.raises(AttributeError, match="no probability output"):
        model.predict_proba(images)
    pact = centrist.train_images(images, labels, encoder="pact", levels=1)
    assert pact.has_probability and pact.classifier == "kernel-svm"
    p = pact.predict_proba(images)
    np.testing.assert_allclose(p.sum(axis=1), 1.0, rtol=1e-5)
    np.testing.assert_array_equal(p, pact.decision_function(images))
    np.testing.assert_array_equal(p.argmax(axis=1), pact.predict_labels(images))
    votes = centrist.train_images(images, labels, encoder="pact", levels=1, svm_probability=False)
    assert not votes.has_probability and "probability" not in repr(votes)


def test_two_class_models(tmp_path):
    _, images, labels = write_dataset(tmp_path, per_class=5, classes=("horizontal", "vertical"))
    m = centrist.train_images(images, labels, **FAST)
    s = m.decision_function(images)
    np.testing.assert_array_equal(s[:, 0], -s[:, 1])  # one problem: (f, -f)
    np.testing.assert_array_equal(m.predict_labels(images), labels)


def test_working_resolution(dataset):
    _, _, images, labels = dataset
    auto = centrist.train_images(images, labels, **FAST)
    assert auto.resolution == 64  # sqrt(64 x 72) = 67.9, rounded to a multiple of the 8 px grid step
    native = centrist.train_images(images, labels, image_size="native", **FAST)
    assert native.resolution == 0
    # Every image is brought to the working resolution: a 2x enlargement is
    # described at the scale of the training images.
    big = np.kron(images[0], np.ones((2, 2), np.uint8))
    assert auto.predict(big) == auto.predict(images[0])


def test_repr_and_properties(model):
    assert repr(model) == "<centrist.Model bow, hik-svm, 3 classes, 248 features>"
    assert model.num_classes == 3 and model.min_image_side == 18
    assert set(model.provenance) >= {"training_images", "seed", "created", "training_accuracy", "stage_seconds"}
    with pytest.raises(TypeError):
        centrist.Model()
