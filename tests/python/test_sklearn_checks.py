"""scikit-learn's estimator checks that apply to an image classifier.

scikit-learn's checks (sklearn.utils.estimator_checks, 1.2) feed X as 2-D
float matrices. CentristClassifier takes images, so check_estimator would
skip it (its X_types tag is "3darray", as PatchExtractor's); we run every
check that does not need to fit 2-D float data, unchanged, and, for the
checks that do, an image version of the same contract below. The excluded
checks and why:

- check_estimators_dtypes, check_dtype_object, check_estimators_fit_returns_self,
  check_pipeline_consistency, check_estimators_overwrite_params,
  check_estimators_pickle, check_classifier_data_not_an_array,
  check_classifiers_classes, check_classifiers_train (3 variants),
  check_supervised_y_2d, check_decision_proba_consistency,
  check_methods_sample_order_invariance, check_methods_subset_invariance,
  check_dict_unchanged, check_dont_overwrite_parameters, check_fit_idempotent,
  check_fit_check_is_fitted, check_fit2d_predict1d, check_fit_score_takes_y,
  check_estimators_nan_inf: they fit 2-D float X (which is not a sequence of
  images and is rightly refused); each has an image version here.
- check_estimators_empty_data_messages, check_fit2d_1feature: they require
  scikit-learn's wording for feature matrices ("0 feature(s)", "1 feature(s)");
  images have no feature count. Empty data is tested in image form below.
- check_n_features_in: an image classifier has no n_features_in_.
- check_sample_weights_*, check_class_weight_classifiers,
  check_estimators_partial_fit_n_features, check_classifier_multioutput,
  check_classifiers_multilabel_*, check_non_transformer_estimators_n_iter,
  check_nonsquare_error, check_sparsify_coefficients: no sample_weight,
  class_weight, partial_fit, multi-output, max_iter, pairwise input or
  coef_, so there is nothing for them to test.
"""

import pickle
import warnings

import numpy as np
import pytest
from sklearn.base import clone
from sklearn.exceptions import DataConversionWarning, NotFittedError
from sklearn.utils import estimator_checks as ec

from centrist.sklearn import CentristClassifier
from conftest import FAST, write_dataset

APPLICABLE = [
    ec.check_no_attributes_set_in_init,
    ec.check_parameters_default_constructible,
    ec.check_get_params_invariance,
    ec.check_set_params,
    ec.check_estimator_get_tags_default_keys,
    ec.check_estimators_unfitted,
    ec.check_classifiers_regression_target,
    ec.check_supervised_y_no_nan,
    ec.check_classifiers_one_label,
    ec.check_complex_data,
    ec.check_estimator_sparse_data,
    ec.check_fit1d,
    ec.check_fit2d_1sample,
    ec.check_requires_y_none,
]


@pytest.mark.parametrize("check", APPLICABLE, ids=lambda c: c.__name__)
def test_sklearn_check(check):
    check("CentristClassifier", CentristClassifier(**FAST))


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    _, images, labels = write_dataset(tmp_path_factory.mktemp("checks"), per_class=6)
    return images, np.array(["x", "y", "z"])[labels]


def fitted(data, **params):
    return CentristClassifier(**FAST, **params).fit(*data)


def test_fit_returns_self_and_keeps_the_parameters(data):
    # check_estimators_fit_returns_self, check_estimators_overwrite_params,
    # check_dont_overwrite_parameters, check_no_attributes_set_in_init after fit.
    clf = CentristClassifier(**FAST, C=2.0)
    params = clf.get_params()
    assert clf.fit(*data) is clf
    assert clf.get_params() == params
    public = {k for k in vars(clf) if not k.startswith("_")}
    assert public - set(params) == {"classes_", "model_"}


def test_fit_is_idempotent_and_deterministic(data):
    # check_fit_idempotent: fitting twice gives the same model.
    clf = fitted(data)
    first = clf.decision_function(data[0])
    clf.fit(*data)
    np.testing.assert_array_equal(clf.decision_function(data[0]), first)
    np.testing.assert_array_equal(fitted(data).decision_function(data[0]), first)


def test_predicting_changes_nothing(data):
    # check_dict_unchanged
    clf = fitted(data, encoder="pact", levels=1)
    before = pickle.dumps(clf)
    for method in ("predict", "decision_function", "predict_proba", "predict_log_proba", "score"):
        args = (data[0], data[1]) if method == "score" else (data[0],)
        getattr(clf, method)(*args)
        assert pickle.dumps(clf) == before, method


def test_subsets_and_order_do_not_change_predictions(data):
    # check_methods_subset_invariance, check_methods_sample_order_invariance
    images = data[0]
    clf = fitted(data, encoder="pact", levels=1)
    order = np.random.default_rng(0).permutation(len(images))
    for method in ("predict", "decision_function", "predict_proba"):
        whole = getattr(clf, method)(images)
        np.testing.assert_array_equal(getattr(clf, method)([images[i] for i in order]), whole[order])
        np.testing.assert_array_equal(getattr(clf, method)(images[:5]), whole[:5])
        np.testing.assert_array_equal(getattr(clf, method)(images[5:]), whole[5:])


def test_decision_function_and_predict_proba_rank_alike(data):
    # check_decision_proba_consistency
    clf = fitted(data, encoder="pact", levels=1)
    d, p = clf.decision_function(data[0]), clf.predict_proba(data[0])
    np.testing.assert_array_equal(np.argsort(d, axis=1), np.argsort(p, axis=1))


def test_classes_train_and_pickle(data):
    # check_classifiers_classes, check_classifiers_train, check_estimators_pickle
    images, y = data
    for labels in (y, np.unique(y, return_inverse=True)[1] * 2 + 1):
        clf = CentristClassifier(**FAST).fit(images, labels)
        np.testing.assert_array_equal(clf.classes_, np.unique(labels))
        predicted = clf.predict(images)
        assert predicted.shape == (len(images),) and (predicted == labels).mean() > 0.9
        d = clf.decision_function(images)
        assert d.shape == (len(images), 3)
        np.testing.assert_array_equal(clf.classes_[d.argmax(axis=1)], predicted)
        again = pickle.loads(pickle.dumps(clf))
        np.testing.assert_array_equal(again.decision_function(images), d)


def test_data_not_an_array_and_dtypes(data):
    # check_classifier_data_not_an_array, check_estimators_dtypes: a list, an
    # object array and a stacked array, and uint8 / uint16 / float32 / float64
    # pixels of the same images give the same model.
    images, y = data
    expected = fitted(data).decision_function(images)
    stacked = np.stack(images)
    objects = np.empty(len(images), dtype=object)
    objects[:] = images
    for X in (stacked, objects, tuple(images), [im.astype(np.uint16) * 257 for im in images],
              [im.astype(np.float32) / 255 for im in images], [im / 255.0 for im in images]):
        clf = CentristClassifier(**FAST).fit(X, list(y))
        np.testing.assert_array_equal(clf.decision_function(X), expected)


def test_unfitted_and_bad_data(data):
    # check_fit_check_is_fitted, check_fit2d_predict1d, check_fit_score_takes_y,
    # check_estimators_nan_inf, check_estimators_empty_data_messages in image form.
    images, y = data
    clf = CentristClassifier(**FAST)
    with pytest.raises(NotFittedError):
        clf.predict(images)
    clf.fit(images, y)
    with pytest.raises(ValueError, match="X: expected a sequence of images .* got a 2-D uint8 array of shape \\(64, 72\\)"):
        clf.predict(images[0])  # one image is not a sequence of images
    with pytest.raises(ValueError, match="got a 2-D float64 array of shape \\(18, 3\\)"):
        clf.fit(np.random.default_rng(0).random((18, 3)), y)  # a feature matrix
    bad = [im.astype(np.float32) / 255 for im in images]
    bad[3][5, 5] = np.nan
    with pytest.raises(ValueError, match="images\\[3\\]: the image contains NaN or infinity"):
        CentristClassifier(**FAST).fit(bad, y)
    with pytest.raises(ValueError, match="NaN or infinity"):
        clf.predict(bad)
    with pytest.raises(ValueError, match="0 sample"):
        CentristClassifier(**FAST).fit([], [])
    with pytest.raises(ValueError, match="inconsistent numbers of samples"):
        CentristClassifier(**FAST).fit(images[:-1], y)
    with pytest.warns(DataConversionWarning):
        CentristClassifier(**FAST).fit(images, y.reshape(-1, 1))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert clone(clf).fit(images, y).score(images, y) > 0.9
