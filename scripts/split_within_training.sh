#!/usr/bin/env bash
# split_within_training.sh SPLIT > VALIDATION_SPLIT
#
# A validation split made of a split's training images only: in each class,
# every other training image (in the file's order) stays in training, the
# rest become the validation ("test") images. Choices measured on it never
# see the split's test images (docs/robustness.md uses it).
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: $0 SPLIT_FILE" >&2; exit 2; }
awk '$1 == "train" {
  split($2, parts, "/"); cls = parts[1];
  print ((seen[cls]++ % 2 == 0) ? "train" : "test"), $2
}' "$1"
