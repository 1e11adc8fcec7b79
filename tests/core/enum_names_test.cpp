#include "core/enum_names.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "core/model_file.hpp"
#include "core/text_format.hpp"

namespace centrist::core {
namespace {

enum class Colour { red, green, blue };
constexpr EnumName<Colour> kColourNames[] = {{Colour::red, "red"}, {Colour::green, "green"}, {Colour::blue, "blue"}};

TEST(EnumNames, NamesAndValuesRoundTrip) {
  for (const auto& n : kColourNames) {
    EXPECT_EQ(name_of(kColourNames, n.value), n.name);
    EXPECT_EQ(value_of(kColourNames, n.name, "colour"), n.value);
  }
  EXPECT_EQ(name_of(kColourNames, static_cast<Colour>(7)), "unknown");
}

TEST(EnumNames, BadNameListsTheAcceptedOnes) {
  try {
    value_of(kColourNames, "mauve", "colour");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "colour must be red, green or blue, not 'mauve'");
  }
}

enum class Shape { circle, square };
CENTRIST_ENUM_NAMES(Shape, shape_from_string, "shape", {Shape::circle, "circle"}, {Shape::square, "square"})

TEST(EnumNames, TheMacroDefinesBothFunctionsFromOneTable) {
  EXPECT_EQ(to_string(Shape::square), "square");
  EXPECT_EQ(to_string(static_cast<Shape>(5)), "unknown");
  EXPECT_EQ(shape_from_string("circle"), Shape::circle);
  try {
    shape_from_string("cube");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "shape must be circle or square, not 'cube'");
  }
}

TEST(EnumNames, ArchiveFormatUsesTheTable) {
  EXPECT_EQ(to_string(ArchiveFormat::xml), "xml");
  EXPECT_EQ(archive_format_from_string("text"), ArchiveFormat::text);
  EXPECT_THROW(archive_format_from_string("json"), std::invalid_argument);
}

TEST(TextFormat, PercentWithTheGivenDigits) {
  EXPECT_EQ(format_percent(0.8287), "82.9%");
  EXPECT_EQ(format_percent(0.8287, 2), "82.87%");
  EXPECT_EQ(format_percent(1.0, 0), "100%");
  EXPECT_EQ(format_percent(0.0), "0.0%");
}

TEST(TextFormat, NumbersAreTheWholeTextAndFinite) {
  EXPECT_EQ(parse_number("0.5"), 0.5);
  EXPECT_EQ(parse_number("1e-3"), 1e-3);
  EXPECT_EQ(parse_number("-2"), -2.0);
  for (const char* bad : {"", "2x", "x2", " ", "1e999", "inf", "nan", "1,5"})
    EXPECT_FALSE(parse_number(bad).has_value()) << bad;
}

}  // namespace
}  // namespace centrist::core
