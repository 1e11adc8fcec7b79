// Boost.Serialization support for the matrix types the trained objects hold
// (Eigen dense matrices, cv::Mat, core::LargeVector), in one place. Include it in a type's
// header where its serialize() archives such members.
#pragma once

#include <cstdint>
#include <stdexcept>

#include <Eigen/Core>
#include <boost/preprocessor/seq/for_each.hpp>
#include <boost/preprocessor/stringize.hpp>
#include <boost/preprocessor/tuple/elem.hpp>
#include <boost/serialization/array_wrapper.hpp>
#include <boost/serialization/level.hpp>
#include <boost/serialization/nvp.hpp>
#include <boost/serialization/split_free.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/vector.hpp>
#include <opencv2/core.hpp>

#include "core/large_pages.hpp"

/// Archives members of `object` under their own names, in order:
///   CENTRIST_ARCHIVE_FIELDS(ar, p, (tolerance)(max_iterations)(shrinking));
/// is `ar & make_nvp("tolerance", p.tolerance);` and so on, each name
/// written once. The member names are the field names of xml archives (the
/// binary and text ones do not store names), so renaming a member renames
/// its xml field.
#define CENTRIST_ARCHIVE_FIELDS(ar, object, fields) \
  BOOST_PP_SEQ_FOR_EACH(CENTRIST_ARCHIVE_FIELD_, (ar, object), fields) static_assert(true)
#define CENTRIST_ARCHIVE_FIELD_(r, ar_and_object, field)                                 \
  BOOST_PP_TUPLE_ELEM(2, 0, ar_and_object) & ::boost::serialization::make_nvp(BOOST_PP_STRINGIZE(field), \
                                                                             BOOST_PP_TUPLE_ELEM(2, 1, ar_and_object).field);

namespace centrist::core {

/// Archives name / value pairs in order, for members whose field name is not
/// their own (CENTRIST_ARCHIVE_FIELDS is for those whose name is):
///   archive_named(ar, "tasks", tasks_, "support_vectors", support_);
/// is `ar & make_nvp("tasks", tasks_); ar & make_nvp("support_vectors", support_);`.
template <class Archive, class T, class... More>
void archive_named(Archive& ar, const char* name, T& value, More&... more) {
  ar & ::boost::serialization::make_nvp(name, value);
  if constexpr (sizeof...(More) > 0) archive_named(ar, more...);
}

}  // namespace centrist::core

namespace boost::serialization {

// A LargeVector of numbers is archived as a std::vector of them (Boost
// gives that level to std::vector with the default allocator only): without
// it the archive would carry class information, and files written with
// std::vector members would no longer read back.
template <class T>
struct implementation_level<std::vector<T, centrist::core::LargePageAllocator<T>>> {
  typedef mpl::integral_c_tag tag;
  typedef mpl::int_<object_serializable> type;
  BOOST_STATIC_CONSTANT(int, value = object_serializable);
};

template <class Archive, typename S, int R, int C, int O, int MR, int MC>
void serialize(Archive& ar, Eigen::Matrix<S, R, C, O, MR, MC>& m, const unsigned int /*version*/) {
  Eigen::Index rows = m.rows();
  Eigen::Index cols = m.cols();
  ar& make_nvp("rows", rows);
  ar& make_nvp("cols", cols);
  if (Archive::is_loading::value) {
    if (rows < 0 || cols < 0 || (R != Eigen::Dynamic && rows != R) || (C != Eigen::Dynamic && cols != C) ||
        (rows > 0 && cols > (Eigen::Index{1} << 40) / rows)) {
      throw std::runtime_error("matrix with invalid shape in archive");
    }
    m.resize(rows, cols);
  }
  ar& make_nvp("data", make_array(m.data(), static_cast<std::size_t>(m.size())));
}

template <class Archive>
void save(Archive& ar, const cv::Mat& m, const unsigned int /*version*/) {
  int rows = m.rows, cols = m.cols, type = m.type();
  ar& make_nvp("rows", rows);
  ar& make_nvp("cols", cols);
  ar& make_nvp("type", type);
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  const std::size_t bytes = c.total() * c.elemSize();
  ar& make_nvp("data", make_array(c.ptr<std::uint8_t>(), bytes));
}

template <class Archive>
void load(Archive& ar, cv::Mat& m, const unsigned int /*version*/) {
  int rows = 0, cols = 0, type = 0;
  ar& make_nvp("rows", rows);
  ar& make_nvp("cols", cols);
  ar& make_nvp("type", type);
  if (rows < 0 || cols < 0 || static_cast<long long>(rows) * cols > (1LL << 34)) {
    throw std::runtime_error("cv::Mat with invalid shape in archive");
  }
  m.create(rows, cols, type);
  ar& make_nvp("data", make_array(m.ptr<std::uint8_t>(), m.total() * m.elemSize()));
}

template <class Archive>
void serialize(Archive& ar, cv::Mat& m, const unsigned int version) {
  split_free(ar, m, version);
}

}  // namespace boost::serialization
