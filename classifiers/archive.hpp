// Boost.Serialization of the shared pieces that trained classifiers archive:
// enums by name (readable text/xml archives, robust to reordering), kernel
// parameters, sparse rows, solver and multi-class parameters, binary tasks
// and solver statistics. Every type has a BOOST_CLASS_VERSION (0) and
// archives its fields with make_nvp, so the xml archive works.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <boost/serialization/nvp.hpp>
#include <boost/serialization/split_free.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/vector.hpp>
#include <boost/serialization/version.hpp>

#include "classifiers/multiclass.hpp"
#include "classifiers/smo_solver.hpp"
#include "core/serialization.hpp"
#include "kernels/kernel_functions.hpp"
#include "kernels/sparse_rows.hpp"

namespace centrist::classifiers::detail {

/// Archives an enum as its name; loading an unknown name throws
/// std::invalid_argument (load_object reports it as a ModelFileError).
template <class Archive, class Enum, class ToString, class FromString>
void archive_enum(Archive& ar, const char* name, Enum& value, ToString to_name, FromString from_name) {
  if constexpr (Archive::is_saving::value) {
    std::string s = to_name(value);
    ar& boost::serialization::make_nvp(name, s);
  } else {
    std::string s;
    ar& boost::serialization::make_nvp(name, s);
    value = from_name(s);
  }
}

/// The same with the enum's own to_string (found by argument-dependent
/// lookup) and its `from_string` (std::string_view -> Enum).
template <class Archive, class Enum, class FromString>
void archive_enum(Archive& ar, const char* name, Enum& value, FromString from_string) {
  archive_enum(ar, name, value, [](Enum e) { return to_string(e); }, from_string);
}

}  // namespace centrist::classifiers::detail

namespace boost::serialization {

template <class Archive>
void serialize(Archive& ar, centrist::kernels::KernelParams& p, const unsigned int /*version*/) {
  centrist::classifiers::detail::archive_enum(ar, "kind", p.kind, centrist::kernels::kernel_kind_from_string);
  ar& make_nvp("gamma", p.gamma);
}

template <class Archive>
void save(Archive& ar, const centrist::kernels::SparseRows& s, const unsigned int /*version*/) {
  std::uint64_t cols = s.cols();
  std::vector<std::uint64_t> row_start(s.row_start().begin(), s.row_start().end());
  centrist::core::archive_named(ar, "cols", cols, "row_start", row_start, "indices", s.indices(), "values", s.values());
}

template <class Archive>
void load(Archive& ar, centrist::kernels::SparseRows& s, const unsigned int /*version*/) {
  std::uint64_t cols = 0;
  std::vector<std::uint64_t> row_start;
  centrist::core::LargeVector<std::uint32_t> indices;
  centrist::core::LargeVector<float> values;
  centrist::core::archive_named(ar, "cols", cols, "row_start", row_start, "indices", indices, "values", values);
  // from_csr checks the structure, so a damaged archive cannot index out of range.
  s = centrist::kernels::SparseRows::from_csr(static_cast<std::size_t>(cols),
                                              std::vector<std::size_t>(row_start.begin(), row_start.end()),
                                              std::move(indices), std::move(values));
}

template <class Archive>
void serialize(Archive& ar, centrist::kernels::SparseRows& s, const unsigned int version) {
  split_free(ar, s, version);
}

template <class Archive>
void serialize(Archive& ar, centrist::classifiers::SmoParams& p, const unsigned int /*version*/) {
  CENTRIST_ARCHIVE_FIELDS(ar, p, (tolerance)(max_iterations)(shrinking));
}

template <class Archive>
void serialize(Archive& ar, centrist::classifiers::SmoStats& s, const unsigned int /*version*/) {
  CENTRIST_ARCHIVE_FIELDS(ar, s,
                          (iterations)(converged)(objective)(max_violation)(support_vectors)(bounded_support_vectors));
}

template <class Archive>
void serialize(Archive& ar, centrist::classifiers::MulticlassParams& p, const unsigned int /*version*/) {
  centrist::classifiers::detail::archive_enum(ar, "strategy", p.strategy, centrist::classifiers::multiclass_strategy_from_string);
  CENTRIST_ARCHIVE_FIELDS(ar, p, (class_weights)(balanced));
}

template <class Archive>
void serialize(Archive& ar, centrist::classifiers::BinaryTask& t, const unsigned int /*version*/) {
  CENTRIST_ARCHIVE_FIELDS(ar, t, (positive)(negative));
}

}  // namespace boost::serialization

BOOST_CLASS_VERSION(centrist::kernels::KernelParams, 0)
BOOST_CLASS_VERSION(centrist::kernels::SparseRows, 0)
BOOST_CLASS_VERSION(centrist::classifiers::SmoParams, 0)
BOOST_CLASS_VERSION(centrist::classifiers::SmoStats, 0)
BOOST_CLASS_VERSION(centrist::classifiers::MulticlassParams, 0)
BOOST_CLASS_VERSION(centrist::classifiers::BinaryTask, 0)
