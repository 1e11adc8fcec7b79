"""Codebook, BowEncoder and SpatialPact from NumPy: the CLI's results, round trips."""

import numpy as np
import pytest

import centrist
from conftest import synthetic_scene


def test_codebook_equals_the_clis(cli, dataset, tmp_path):
    root, files, images, _ = dataset
    out = tmp_path / "words.cnt"
    cli("codebook", "--data", root, "--out", out, "--words", 6, "--seed", 3, "--kernel", "hik", "--quiet")
    from_cli = centrist.Codebook.load(out)
    from_arrays = centrist.Codebook.train(images, words=6, seed=3, kernel="hik")
    from_files = centrist.Codebook.train([str(f) for f in files], words=6, seed=3, kernel="hik")
    for c in (from_arrays, from_files):
        np.testing.assert_array_equal(c.centres, from_cli.centres)
        assert c.training_info == from_cli.training_info
    assert len(from_cli) == 6 and from_cli.kernel == "hik" and from_cli.patch_size == 16 and from_cli.step == 8


def test_codebook_assign_save_load(dataset, tmp_path):
    images = dataset[2]
    cb = centrist.Codebook.train(images, words=5, seed=1)
    assert cb.kernel == "euclidean" and cb.centres.shape == (5, 256) and cb.normalization == "sqrt"
    words = cb.assign(images[0])
    assert words.dtype == np.int32 and words.shape == (42,) and words.min() >= -1 and words.max() < 5
    assert cb.resolution == 64  # the median sqrt(64 x 72) = 67.9, rounded to the 8 px grid step
    at_resolution = centrist.prepare_image(images[0], cb.resolution)
    assert at_resolution.shape == (60, 68)
    np.testing.assert_array_equal(cb.assign(centrist.dense_centrist(at_resolution)), words)
    flat = np.full((40, 40), 77, np.uint8)
    assert (cb.assign(flat) == -1).all()  # variance 0 < 5: every patch left out
    cb.save(tmp_path / "w.cnt")
    again = centrist.Codebook.load(tmp_path / "w.cnt")
    np.testing.assert_array_equal(again.centres, cb.centres)
    np.testing.assert_array_equal(again.assign(images[1]), cb.assign(images[1]))
    again.save(tmp_path / "w2.cnt")
    assert (tmp_path / "w2.cnt").read_bytes() == (tmp_path / "w.cnt").read_bytes()
    np.testing.assert_array_equal(cb.assign(images[1], method="flann") >= -1, True)
    with pytest.raises(ValueError, match="fewer than the 500 codewords"):
        centrist.Codebook.train(images[:2], words=500)


def test_bow_encoder(dataset, cli, tmp_path):
    root, _, images, _ = dataset
    cb = centrist.Codebook.train(images, words=6, seed=2)
    enc = centrist.BowEncoder(cb)
    assert enc.dimension == 6 * 31 and enc.words == 6 and enc.levels == 2
    v = enc.encode(images[0])
    assert v.shape == (186,) and v.dtype == np.float32
    np.testing.assert_array_equal(enc.encode(centrist.dense_centrist(centrist.prepare_image(images[0], cb.resolution))), v)
    batch = enc.encode(images)
    assert batch.shape == (len(images), 186)
    np.testing.assert_array_equal(batch[0], v)
    # level normalisation with spm weights: levels 0, 1, 2 sum to 1/4, 1/4, 1/2.
    np.testing.assert_allclose([v[:6].sum(), v[6:36].sum(), v[36:].sum()], [0.25, 0.25, 0.5], rtol=1e-5)
    # `centrist encode` writes the same rows.
    cb.save(tmp_path / "w.cnt")
    cli("encode", "--codebook", tmp_path / "w.cnt", "--data", root, "--out", tmp_path / "f.npy", "--format", "npy")
    np.testing.assert_array_equal(np.load(tmp_path / "f.npy"), batch)
    level1 = centrist.BowEncoder(cb, levels=1, bow_norm="block", level_weights="uniform")
    assert level1.encode(images[0]).shape == (36,)  # (1 + 5) blocks
    with pytest.raises(ValueError, match="normali"):
        centrist.BowEncoder(cb, bow_norm="l7")


def test_spatial_pact(dataset, tmp_path):
    images = dataset[2]
    pact = centrist.SpatialPact.train(images, components=10)
    assert pact.dimension == 31 * 12 and pact.params["components"] == 10
    f = pact.describe(images)
    assert f.shape == (len(images), 372) and f.dtype == np.float32
    np.testing.assert_array_equal(pact.describe(images[3]), f[3])
    pact.save(tmp_path / "p.cnt")
    np.testing.assert_array_equal(centrist.SpatialPact.load(tmp_path / "p.cnt").describe(images), f)
    sobel = centrist.SpatialPact.train(images, levels=1, components=5, sobel=True, block_stats=False)
    assert sobel.dimension == 2 * 6 * 5
    with pytest.raises(ValueError, match="image 40x10 is too small for a level-2 pyramid"):
        pact.describe(synthetic_scene(0, 10, 40))
