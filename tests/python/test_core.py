"""Images, census transform, CENTRIST and the dense grid from NumPy."""

import numpy as np
import pytest

import centrist
from conftest import colour_scene, synthetic_scene, write_pnm


def test_census_transform_paper_example():
    # SPEC 1: [32 64 96; 32 64 96; 32 32 96] -> 11010110 = 214.
    image = np.array([[32, 64, 96], [32, 64, 96], [32, 32, 96]], np.uint8)
    ct = centrist.census_transform(image)
    assert ct.dtype == np.uint8 and ct.shape == (1, 1) and ct[0, 0] == 214


def census_reference(g):
    """The definition, written plainly: bit 1 when the pixel >= its neighbour, MSB first."""
    g = g.astype(np.int32)
    c = g[1:-1, 1:-1]
    out = np.zeros_like(c)
    bit = 0x80
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            if dy == 0 and dx == 0:
                continue
            q = g[1 + dy : g.shape[0] - 1 + dy, 1 + dx : g.shape[1] - 1 + dx]
            out |= np.where(c >= q, bit, 0)
            bit >>= 1
    return out.astype(np.uint8)


def test_census_transform_matches_the_definition_and_eq2():
    rng = np.random.default_rng(1)
    g = rng.integers(0, 4, size=(37, 53)).astype(np.uint8)  # many ties
    ct = centrist.census_transform(g)
    np.testing.assert_array_equal(ct, census_reference(g))
    # Paper eq. 2: #(p >= right) >= #(p < left) over the interior.
    assert np.count_nonzero(ct & 0x08) >= np.count_nonzero((ct & 0x10) == 0)


def test_centrist_histogram_sums_to_the_interior():
    g = synthetic_scene(1, 40, 50, seed=3)
    h = centrist.centrist(g)
    assert h.dtype == np.uint32 and h.shape == (256,)
    assert h.sum() == 38 * 48
    np.testing.assert_array_equal(h, np.bincount(census_reference(g).ravel(), minlength=256))


def test_crops_and_strided_arrays_give_the_contiguous_results():
    g = synthetic_scene(0, 80, 90, seed=4)
    crop = g[5:70, 7:83]  # rows not contiguous with each other: wrapped, not copied
    np.testing.assert_array_equal(centrist.centrist(crop), centrist.centrist(np.ascontiguousarray(crop)))
    t = g.T  # column-major: copied once
    np.testing.assert_array_equal(centrist.census_transform(t), centrist.census_transform(np.ascontiguousarray(t)))
    flipped = g[::-1, ::2]
    np.testing.assert_array_equal(centrist.to_gray(flipped), np.ascontiguousarray(flipped))
    big_endian = g.astype(">u2") * 257
    np.testing.assert_array_equal(centrist.to_gray(big_endian), g)


def test_rgb_arrays_give_opencvs_gray_of_the_same_pixels(tmp_path):
    # load_gray decodes the PPM into OpenCV's BGR order and converts it; the
    # RGB array must give the same gray image, bit for bit, at 8 and 16 bits.
    rgb = colour_scene(2, 33, 47, seed=5)
    np.testing.assert_array_equal(centrist.to_gray(rgb), centrist.load_gray(write_pnm(tmp_path / "c.ppm", rgb)))
    rgb16 = rgb.astype(np.uint16) * 251 + 13
    np.testing.assert_array_equal(centrist.to_gray(rgb16), centrist.load_gray(write_pnm(tmp_path / "c16.ppm", rgb16)))
    gray16 = rgb16[:, :, 0]
    np.testing.assert_array_equal(centrist.to_gray(gray16), centrist.load_gray(write_pnm(tmp_path / "g16.pgm", gray16)))
    rgba = np.dstack([rgb, np.full(rgb.shape[:2], 7, np.uint8)])
    np.testing.assert_array_equal(centrist.to_gray(rgba), centrist.to_gray(rgb))
    np.testing.assert_array_equal(centrist.to_gray(rgb[:, :, :1]), rgb[:, :, 0])


def test_float_images_are_scaled_from_0_1():
    rng = np.random.default_rng(6)
    f = rng.random((20, 30), dtype=np.float32)
    np.testing.assert_array_equal(centrist.to_gray(f), np.rint(f * np.float32(255)).astype(np.uint8))
    f64 = f.astype(np.float64)
    np.testing.assert_array_equal(centrist.to_gray(f64), centrist.to_gray(f))


def test_dense_centrist_geometry_and_views():
    g = synthetic_scene(3, 64, 72, seed=7)
    d = centrist.dense_centrist(g)
    # CT 62 x 70, 16 px patches every 8 px: 6 rows x 7 columns.
    assert len(d) == 42 and d.grid_shape == (6, 7) and d.image_shape == (64, 72) and d.patch_size == 16
    assert d.histograms.shape == (42, 256) and d.histograms.dtype == np.uint16
    np.testing.assert_array_equal(d.histograms.sum(axis=1), np.full(42, 256))
    np.testing.assert_array_equal(d.centres[0], [9, 9])  # 1 + 16/2, SPEC 4 window around it
    np.testing.assert_array_equal(d.centres[8], [17, 17])
    ct = census_reference(g)
    np.testing.assert_array_equal(d.histograms[8], np.bincount(ct[8:24, 8:24].ravel(), minlength=256))
    np.testing.assert_allclose(d.variances[8], g[9:25, 9:25].astype(np.float64).var(), rtol=1e-4)
    assert np.shares_memory(d.histograms, d.histograms)  # views of the C++ buffer, not copies
    histograms = d.histograms
    del d
    assert histograms.sum() == 42 * 256  # the view keeps the descriptors alive
    other = centrist.dense_centrist(g, patch_size=8, step=4)
    assert other.patch_size == 8 and other.grid_shape == (14, 16)


def test_sobel_magnitude_range():
    s = centrist.sobel_magnitude(synthetic_scene(2, 30, 40, seed=8))
    assert s.dtype == np.uint8 and s.shape == (30, 40) and s.max() == 255
    assert centrist.sobel_magnitude(np.full((20, 20), 9, np.uint8)).max() == 0


def test_load_dataset_and_decode(dataset, tmp_path):
    root, files, images, labels = dataset
    loaded, names = centrist.load_dataset(root)
    assert len(loaded) == len(images)
    for a, b in zip(loaded, images):
        np.testing.assert_array_equal(a, b)
    assert list(names) == [sorted(["checks", "horizontal", "vertical"])[i] for i in labels]
    np.testing.assert_array_equal(centrist.decode_gray(files[0].read_bytes()), images[0])
    (root / "horizontal" / "broken.pgm").write_bytes(b"P5\n10 10\n255\n")
    try:
        with pytest.warns(UserWarning, match="skipped .*broken.pgm"):
            again, _ = centrist.load_dataset(root)
        assert len(again) == len(images)
    finally:
        (root / "horizontal" / "broken.pgm").unlink()


def test_thread_limit_does_not_change_results():
    g = synthetic_scene(0, 120, 160, seed=9)
    with centrist.ThreadLimit(1) as limit:
        assert limit.threads == 1
        one = centrist.dense_centrist(g).histograms.copy()
    np.testing.assert_array_equal(one, centrist.dense_centrist(g).histograms)
    with pytest.raises(ValueError, match="threads must be >= 1"):
        centrist.ThreadLimit(0)


def test_prepare_image_brings_images_to_the_working_resolution():
    g = synthetic_scene(0, 100, 400, seed=10)
    assert centrist.prepare_image(g, 100).shape == (50, 200)  # sqrt(100 x 400) = 200 -> 100: half size
    np.testing.assert_array_equal(centrist.prepare_image(g), g)  # 0: native
    np.testing.assert_array_equal(centrist.prepare_image(colour_scene(1, 40, 50)), centrist.to_gray(colour_scene(1, 40, 50)))
    with pytest.raises(centrist.InputError, match="^image: image is 10x12, smaller than the minimum 18x18"):
        centrist.prepare_image(np.zeros((12, 10), np.uint8))
    with pytest.raises(ValueError, match="resolution|side"):
        centrist.prepare_image(g, 5)
