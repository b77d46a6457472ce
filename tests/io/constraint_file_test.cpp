#include "hquad/io/constraint_file.h"

#include <gtest/gtest.h>

#include "hquad/errors.h"

using namespace hquad;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_constraints(text, "c.json");
  } catch (const ConstraintError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ConstraintFile, ParsesTheDocumentedExample) {
  const std::string text = R"({"points": [{"vertex": 12, "value": "min"}, {"position": [0.1, 0.2, 0.3], "value": "max"},
    {"vertex": 40, "value": 0.7}], "curves": [{"vertices": [1, 2, 3], "value": 0.25},
    {"positions": [[0, 0, 0], [1, 0, 0]], "value": "min"}], "loops": [{"vertices": [5, 6, 7, 8], "value": 1.0}]})";
  const ConstraintSpec s = parse_constraints(text, "c.json");
  ASSERT_EQ(s.points.size(), 3u);
  EXPECT_EQ(*s.points[0].vertex, 12u);
  EXPECT_EQ(s.points[0].value.resolve(), 0.0);
  EXPECT_EQ(s.points[1].value.resolve(), 1.0);
  EXPECT_EQ(s.points[1].position->y(), 0.2);
  EXPECT_EQ(s.points[2].value.resolve(), 0.7);
  ASSERT_EQ(s.curves.size(), 2u);
  EXPECT_EQ(s.curves[0].vertices, (std::vector<std::size_t>{1, 2, 3}));
  EXPECT_EQ(s.curves[1].positions.size(), 2u);
  ASSERT_EQ(s.loops.size(), 1u);
  EXPECT_EQ(s.loops[0].value.resolve(), 1.0);
  // Writing and reading back gives the same constraints.
  const ConstraintSpec r = parse_constraints(constraints_to_json(s), "again.json");
  EXPECT_EQ(r.points.size(), 3u);
  EXPECT_EQ(r.curves[1].positions[1].x(), 1.0);
  EXPECT_EQ(r.loops[0].vertices.size(), 4u);
}

TEST(ConstraintFile, EveryKeyIsOptional) {
  EXPECT_TRUE(parse_constraints("{}", "c.json").empty());
  EXPECT_EQ(parse_constraints(R"({"loops": []})", "c.json").loops.size(), 0u);
}

TEST(ConstraintFile, ErrorsNameTheItem) {
  EXPECT_NE(error_of("{").find("c.json: not valid JSON"), std::string::npos);
  EXPECT_NE(error_of("[]").find("top level"), std::string::npos);
  EXPECT_NE(error_of(R"({"points": [{"vertex": 1}]})").find("points[0]: missing \"value\""), std::string::npos);
  EXPECT_NE(error_of(R"({"points": [{"vertex": -3, "value": 1}]})").find("points[0].vertex"), std::string::npos);
  EXPECT_NE(error_of(R"({"points": [{"vertex": 1.5, "value": 1}]})").find("non-negative integer"), std::string::npos);
  EXPECT_NE(error_of(R"({"points": [{"vertex": 1, "value": "top"}]})").find("\"top\""), std::string::npos);
  EXPECT_NE(error_of(R"({"points": [{"vertex": 1, "position": [0,0,0], "value": 1}]})").find("exactly one"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"points": [{"position": [0, 0], "value": 1}]})").find("3 numbers"), std::string::npos);
  EXPECT_NE(error_of(R"({"loops": [{"vertices": [1, 2], "value": 1}]})").find("loops[0]: a loop needs at least 3"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"curves": [{"vertices": [1, "x"], "value": 1}]})").find("curves[0].vertices[1]"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"pionts": []})").find("unknown key \"pionts\""), std::string::npos);
}

// Found by fuzzing: a number too large for a double made the JSON library
// throw an exception of another kind, which escaped as a crash.
TEST(ConstraintFile, NumbersOutOfRangeAreErrors) {
  EXPECT_NE(error_of("32e333").find("c.json"), std::string::npos);
  EXPECT_NE(error_of(R"({"points": [{"vertex": 1, "value": 1e999}]})").find("c.json"), std::string::npos);
}
