#!/usr/bin/env python3
"""15-scene from Python: train, cross-validate, save, load and predict.

    PYTHONPATH=build/tools/python /usr/bin/python3 examples/python/scene15.py \
        [--data ../shared/datasets/scene15] [--per-class 100] [--folds 5] [--words 200] [--out scene15.cnt]

The paper's protocol with one random split (SPEC 5): `per_class` training
images per class, the rest for testing, mean per-class accuracy (scikit-learn's
balanced accuracy). The lines between the markers are README.md's "From
Python" example. With the defaults it takes a few minutes on 2 cores (the 5
cross-validation fits and the final one each train a codebook and an SVM).
"""

import argparse

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--data", default="../shared/datasets/scene15", help="dataset folder, one sub-folder per class")
parser.add_argument("--per-class", type=int, default=100, help="training images per class")
parser.add_argument("--folds", type=int, default=5, help="cross-validation folds")
parser.add_argument("--words", type=int, default=200, help="codebook size")
parser.add_argument("--out", default="scene15.cnt", help="model file to write")
args = parser.parse_args()
data, per_class, folds, words, out = args.data, args.per_class, args.folds, args.words, args.out

# -- README "From Python" --
import numpy as np
import centrist
from centrist.sklearn import CentristClassifier
from sklearn.metrics import balanced_accuracy_score
from sklearn.model_selection import cross_val_score

images, labels = centrist.load_dataset(data)  # uint8 gray arrays, class names
rng = np.random.default_rng(0)
train = np.concatenate([rng.choice(np.flatnonzero(labels == c), per_class, replace=False) for c in np.unique(labels)])
test = np.setdiff1d(np.arange(len(labels)), train)
X, y = [images[i] for i in train], labels[train]
clf = CentristClassifier(words=words, kernel="hik")  # the options of `centrist train`
cv = cross_val_score(clf, X, y, cv=folds, scoring="balanced_accuracy")  # mean per-class accuracy
print(f"{folds}-fold cross-validation: {100 * cv.mean():.2f} +- {100 * cv.std():.2f}%")
clf.fit(X, y).model_.save(out)
model = centrist.Model.load(out)
predicted = model.predict([images[i] for i in test])
print(f"{len(test)} test images: {100 * balanced_accuracy_score(labels[test], predicted):.2f}%")
# -- end --
