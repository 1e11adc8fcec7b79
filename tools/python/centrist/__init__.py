"""centrist: scene classification with the CENTRIST descriptor (Wu & Rehg), from NumPy.

    import centrist
    model = centrist.train("scene15", words=200, kernel="hik")   # as `centrist train`
    model.save("scene.cnt")
    model = centrist.Model.load("scene.cnt")
    model.predict(centrist.load_gray("beach.jpg"))               # 'MITcoast'
    model.decision_function(images)                              # n x classes, in parallel

Images are NumPy arrays: H x W gray or H x W x 3 / 4 RGB(A), uint8 (also
uint16, or float in [0, 1]), of any size (models and codebooks bring them
to their working resolution); a list of them (or a stacked N x H x W array)
for many. Arrays whose rows are contiguous are used without a copy.

The functions are the C++ library's (the GIL is released while they run, TBB
uses every core; `with centrist.ThreadLimit(n):` limits it, results do not
change): census_transform, centrist (the 256-bin descriptor), dense_centrist,
Codebook (train / load / save / assign), BowEncoder, SpatialPact, Model,
train (a dataset folder) and train_images (decoded images and labels).
centrist.sklearn.CentristClassifier is a scikit-learn estimator.

Errors: ValueError for bad arguments, TypeError for non-arrays and
unsupported dtypes, FileNotFoundError for missing files, InputError for
unusable images (files or arrays) or dataset folders, ModelFileError for
corrupt or foreign model files (both an OSError and a ValueError); the
messages are the ones `centrist` prints.
"""

from ._centrist import (
    BowEncoder,
    Codebook,
    DenseDescriptors,
    InputError,
    Model,
    ModelFileError,
    SpatialPact,
    ThreadLimit,
    __version__,
    census_transform,
    centrist,
    decode_gray,
    dense_centrist,
    load_dataset,
    load_gray,
    prepare_image,
    sobel_magnitude,
    to_gray,
    train,
    train_images,
    train_options,
)

__all__ = [
    "BowEncoder",
    "Codebook",
    "DenseDescriptors",
    "InputError",
    "Model",
    "ModelFileError",
    "SpatialPact",
    "ThreadLimit",
    "__version__",
    "census_transform",
    "centrist",
    "decode_gray",
    "dense_centrist",
    "load_dataset",
    "load_gray",
    "prepare_image",
    "sobel_magnitude",
    "to_gray",
    "train",
    "train_images",
    "train_options",
]
