// The two evaluation protocols of `centrist experiment` and `centrist train`
// (`--protocol paper|default`): `paper` sets every setting the paper (Wu &
// Rehg) or the authors' code states, so that a result compares like for like
// with the published table; `default` keeps the project's own defaults
// (TrainParams{}); docs/experiments.md has the evidence for each and says
// which are still to be re-chosen on training images.
//
//   TrainParams p = config.params;
//   apply_protocol(Protocol::paper, p);   // no mirror images, native size, LIBSVM's C = 1, ...
//
// What `paper` sets, and where each comes from:
//   - no mirrored training images (the paper trains on the images as given);
//   - native resolution (the paper describes 15-scene's images "about
//     300 x 250" as they are; resizing to a working size is ours);
//   - bag of words: libHIK's patch preprocessing, the authors' code (paper
//     footnote 8; SPEC 4): L1 to integers summing to about 128, patches of
//     pixel variance < 5 left out; libHIK's pyramid of raw codeword counts,
//     level l weighted 2^l (its 15-scene settings normalize = false,
//     ratio = 2: the paper names no pyramid normalisation); the HIK SVM as
//     LIBSVM runs it: one-vs-one, C = 1 (LIBSVM's default: the paper names
//     no C for it);
//   - PACT: RBF (C, gamma) = (8, 2^-7) fixed, "with probability output"
//     (paper IV-C: LIBSVM's -b 1), one-vs-one, features scaled to [-1, 1]
//     (svm-scale, the practice those values come from: SPEC 3); linear SVM
//     C = 2^-5, one-vs-one; 1-NN without block statistics (unchanged);
//   - no cross-validated C (the paper's values are fixed).
// Settings the paper does not state keep our defaults (k-means tolerance,
// iteration cap, k-means++ seeding): docs/experiments.md lists them.
#pragma once

#include <string>
#include <string_view>

#include "classifiers/pipeline/train_params.hpp"

namespace centrist::pipeline {

enum class Protocol { standard, paper };

/// "default", "paper".
std::string to_string(Protocol protocol);
/// @throws std::invalid_argument for a name other than default, paper.
Protocol protocol_from_string(std::string_view name);

/// Sets `params` to `protocol`: Protocol::paper as listed in the file
/// comment (the encoder, pyramid depth, Sobel channel, codebook kernel and
/// classifier kind stay as they are); Protocol::standard changes nothing.
void apply_protocol(Protocol protocol, TrainParams& params);

}  // namespace centrist::pipeline
