"""A scikit-learn classifier over centrist models.

    from centrist.sklearn import CentristClassifier
    from sklearn.model_selection import cross_val_score, GridSearchCV

    images, labels = centrist.load_dataset("scene15")       # uint8 arrays, class names
    clf = CentristClassifier(words=200, kernel="hik")
    cross_val_score(clf, images, labels, cv=5, scoring="balanced_accuracy")
    GridSearchCV(clf, {"C": [2.0, 8.0]}).fit(images, labels)
    clf.fit(images, labels).model_.save("scene.cnt")         # a `centrist` model file

X is a sequence of images (a list or object array of NumPy arrays, or a
stacked N x H x W [x C] array), not a 2-D feature matrix: each image is
H x W gray or H x W x 3 / 4 RGB(A), uint8, uint16 or float in [0, 1]. y may
hold any label values (classes_ is their sorted set, as scikit-learn does);
the model's class names are str() of them.

The keyword arguments are the options of `centrist train` (and of
centrist.train): encoder="pact", words=200, C="auto", ... (None: the
library's default). Fitting trains the whole pipeline (codebook or PCA,
encoding, SVM) on the images; predict, decision_function and predict_proba
give exactly the scores of the C++ model (model_). predict_proba exists
only for configurations with probability output (encoder="pact" with its
default SVM, or svm_probability="on"), as with scikit-learn's SVC.

Pickling stores the model as the bytes of its model file
(Model.to_bytes); an unpickled classifier predicts bit-identical scores.
"""

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.utils.metaestimators import available_if
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_array, check_consistent_length, check_is_fitted, column_or_1d

from . import Model, _centrist

__all__ = ["CentristClassifier"]


def _as_images(X):
    """X as a sequence of images: a stacked array's or an object array's rows;
    other sequences as they are (the library checks each image)."""
    if not isinstance(X, np.ndarray):
        return X
    if X.dtype != object and X.ndim < 3:
        raise ValueError(
            "X: expected a sequence of images (a list of arrays, or an N x H x W [x C] array), "
            f"got a {X.ndim}-D {X.dtype} array of shape {X.shape}"
        )
    return list(X)


def _check_targets(y):
    if y is None:
        raise ValueError("CentristClassifier requires y to be passed, but the target y is None")
    y = check_array(y, ensure_2d=False, dtype=None, input_name="y")
    y = column_or_1d(y, warn=True)
    check_classification_targets(y)
    return y


def _has_probability(self):
    if hasattr(self, "model_"):
        return self.model_.has_probability
    try:
        return _centrist._has_probability(**self.get_params())
    except (TypeError, ValueError):
        return False  # invalid parameters: fit says why


# Mixins first: scikit-learn's method resolution order for tags and score.
class CentristClassifier(ClassifierMixin, BaseEstimator):
    """CENTRIST scene classifier (bag of visual words or spatial PACT, with an SVM).

    Parameters are the options of `centrist train`; see centrist.train_options()
    for the defaults of those left at None.
    """

    def __init__(
        self,
        encoder="bow",
        words=200,
        kmeans_tolerance=None,
        kernel="hik",
        sample=0.25,
        patch=16,
        step=8,
        patch_norm=None,
        patch_scale=None,
        min_variance=None,
        levels=2,
        bow_norm=None,
        level_weights=None,
        assign="exact",
        sobel=False,
        mirror=True,
        components=40,
        classifier=None,
        C=None,
        cv_folds=5,
        gamma=None,
        svm_probability=None,
        image_size="auto",
        seed=0,
        augment_scales=None,
    ):
        self.encoder = encoder
        self.words = words
        self.kmeans_tolerance = kmeans_tolerance
        self.kernel = kernel
        self.sample = sample
        self.patch = patch
        self.step = step
        self.patch_norm = patch_norm
        self.patch_scale = patch_scale
        self.min_variance = min_variance
        self.levels = levels
        self.bow_norm = bow_norm
        self.level_weights = level_weights
        self.assign = assign
        self.sobel = sobel
        self.mirror = mirror
        self.components = components
        self.classifier = classifier
        self.C = C
        self.cv_folds = cv_folds
        self.gamma = gamma
        self.svm_probability = svm_probability
        self.image_size = image_size
        self.seed = seed
        self.augment_scales = augment_scales

    def fit(self, X, y):
        """Trains the pipeline on the images X with labels y; returns self."""
        y = _check_targets(y)
        classes, labels = np.unique(y, return_inverse=True)
        if len(classes) < 2:
            raise ValueError(
                f"CentristClassifier: y has {len(classes)} class; a classifier needs at least two"
            )
        images = _as_images(X)
        check_consistent_length(images, y)
        model = _centrist.train_images(images, labels, [str(c) for c in classes], **self.get_params())
        self.classes_ = classes
        self.model_ = model
        return self

    def predict(self, X):
        """The class of each image (values of classes_)."""
        check_is_fitted(self)
        return self.classes_[self.model_.predict_labels(_as_images(X))]

    def decision_function(self, X):
        """The model's class scores, n_samples x n_classes (columns in classes_ order).

        Two classes: one column, positive for classes_[1], as scikit-learn
        expects: half the difference of the two scores, which is exactly the
        model's score of classes_[1] for an SVM (its scores are (f, -f)).
        """
        check_is_fitted(self)
        scores = self.model_.decision_function(_as_images(X))
        if len(self.classes_) == 2:
            return 0.5 * (scores[:, 1] - scores[:, 0])
        return scores

    @available_if(_has_probability)
    def predict_proba(self, X):
        """Class probabilities (rows sum to 1, columns in classes_ order) of a
        configuration with probability output."""
        check_is_fitted(self)
        return self.model_.predict_proba(_as_images(X))

    @available_if(_has_probability)
    def predict_log_proba(self, X):
        """log(predict_proba(X))."""
        return np.log(self.predict_proba(X))

    def __getstate__(self):
        # A copy: on Python 3.11 object.__getstate__ returns __dict__ itself.
        state = dict(super().__getstate__())
        if isinstance(state.get("model_"), Model):
            state["model_"] = state["model_"].to_bytes()
        return state

    def __setstate__(self, state):
        if isinstance(state.get("model_"), bytes):
            state = dict(state)
            state["model_"] = Model.from_bytes(state["model_"], "<pickled CentristClassifier>")
        super().__setstate__(state)

    def _more_tags(self):
        # Images, not 2-D feature matrices (the tag of scikit-learn's own
        # image estimators, e.g. PatchExtractor).
        return {"X_types": ["3darray"]}
