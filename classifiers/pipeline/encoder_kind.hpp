// The two encoders a model can use (SPEC 3, 4): a bag of visual words over
// dense CENTRIST patches, or spatial PACT.
#pragma once

#include <string>
#include <string_view>

namespace centrist::pipeline {

enum class EncoderKind { bow, pact };
/// "bow", "pact".
std::string to_string(EncoderKind kind);
/// @throws std::invalid_argument for a name other than bow, pact.
EncoderKind encoder_kind_from_string(std::string_view name);

}  // namespace centrist::pipeline
