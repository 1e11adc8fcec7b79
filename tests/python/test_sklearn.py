"""centrist.sklearn.CentristClassifier with scikit-learn's tools."""

import inspect
import pickle

import numpy as np
import pytest
from sklearn.base import clone
from sklearn.model_selection import GridSearchCV, cross_val_score

import centrist
from centrist.sklearn import CentristClassifier
from conftest import FAST, write_dataset


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    """3 classes x 8 images, in class order."""
    _, images, labels = write_dataset(tmp_path_factory.mktemp("sk"), per_class=8)
    return images, labels


def test_parameters_are_the_train_options():
    params = inspect.signature(CentristClassifier).parameters
    assert {name: p.default for name, p in params.items()} == centrist.train_options()
    assert CentristClassifier().get_params() == centrist.train_options()


def test_any_label_values(data):
    images, labels = data
    for y in (np.array(["kitchen", "coast", "forest"])[labels], labels * 5 - 3, labels.astype(float) + 2):
        clf = CentristClassifier(**FAST).fit(images, y)
        np.testing.assert_array_equal(clf.classes_, np.unique(y))
        assert clf.classes_.dtype == y.dtype
        assert clf.model_.class_names == [str(c) for c in np.unique(y)]
        predicted = clf.predict(images)
        assert predicted.dtype == y.dtype and (predicted == y).mean() > 0.9
        assert clf.score(images, y) == (predicted == y).mean()


def test_scores_are_the_models(data):
    images, labels = data
    clf = CentristClassifier(**FAST).fit(images, labels)
    scores = clf.decision_function(images)
    np.testing.assert_array_equal(scores, clf.model_.decision_function(images))
    np.testing.assert_array_equal(clf.classes_[scores.argmax(axis=1)], clf.predict(images))
    assert not hasattr(clf, "predict_proba")


def test_binary_decision_function_is_the_score_of_the_second_class(data):
    images, labels = data
    keep = labels < 2
    two = [im for im, k in zip(images, keep) if k]
    clf = CentristClassifier(**FAST).fit(two, np.array(["b", "a"])[labels[keep]])
    d = clf.decision_function(two)
    assert d.shape == (len(two),)
    np.testing.assert_array_equal(d, clf.model_.decision_function(two)[:, 1])
    np.testing.assert_array_equal(clf.classes_[(d > 0).astype(int)], clf.predict(two))


def test_predict_proba_with_probability_output(data):
    images, labels = data
    clf = CentristClassifier(encoder="pact", levels=1)
    assert hasattr(clf, "predict_proba")  # known from the parameters, before fitting
    clf.fit(images, labels)
    p = clf.predict_proba(images)
    np.testing.assert_array_equal(p, clf.model_.predict_proba(images))
    np.testing.assert_allclose(p.sum(axis=1), 1, rtol=1e-5)
    np.testing.assert_array_equal(np.log(p), clf.predict_log_proba(images))
    assert not hasattr(CentristClassifier(encoder="pact", svm_probability="off"), "predict_proba")
    assert hasattr(CentristClassifier(classifier="kernel-svm", svm_probability=True), "predict_proba") is False


def test_pickle_and_clone(data):
    images, labels = data
    clf = CentristClassifier(**FAST, C=4.0).fit(images, labels)
    state = clf.__getstate__()
    assert isinstance(state["model_"], bytes) and state["model_"] == clf.model_.to_bytes()
    assert isinstance(clf.model_, centrist.Model)  # the estimator itself is unchanged
    again = pickle.loads(pickle.dumps(clf))
    np.testing.assert_array_equal(again.decision_function(images), clf.decision_function(images))
    np.testing.assert_array_equal(again.classes_, clf.classes_)
    assert again.get_params() == clf.get_params()
    fresh = clone(clf)
    assert fresh.get_params() == clf.get_params() and not hasattr(fresh, "model_")


def test_cross_val_score_and_grid_search(data):
    images, labels = data
    scores = cross_val_score(CentristClassifier(**FAST), images, labels, cv=2, scoring="balanced_accuracy")
    assert scores.shape == (2,) and scores.min() > 0.8
    search = GridSearchCV(CentristClassifier(**FAST), {"C": [0.5, 8.0], "words": [4, 8]}, cv=2).fit(images, labels)
    assert set(search.cv_results_["param_C"]) == {0.5, 8.0}
    assert isinstance(search.best_estimator_, CentristClassifier)
    assert search.best_estimator_.model_.bow.words == search.best_params_["words"]
    assert search.score(images, labels) > 0.9


def test_fit_with_the_clis_options_equals_centrist_train(data, tmp_path):
    images, labels = data
    clf = CentristClassifier(encoder="pact", levels=0, mirror=False, seed=4).fit(images, labels)
    model = centrist.train_images(images, labels, [str(c) for c in clf.classes_], encoder="pact", levels=0,
                                  mirror=False, seed=4)
    np.testing.assert_array_equal(clf.decision_function(images), model.decision_function(images))
