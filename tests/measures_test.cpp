// The measure registry (app/trajectory/measures.h): what each table reads of
// it, the docs' table of it, and the measures a run's frames give.

#include "app/trajectory/measures.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "test_support.h"

namespace cot {
namespace {

// The backquoted names of the first cell of each row of the table under
// "## results.csv" in docs/campaign-format.md, in order.
std::vector<std::string> documented_columns() {
  std::ifstream in(test::source_dir() / "docs" / "campaign-format.md");
  std::string line;
  bool in_section = false, in_table = false;
  std::vector<std::string> names;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) in_section = line == "## results.csv";
    if (!in_section) continue;
    if (line.rfind("| column | meaning |", 0) == 0) {
      in_table = true;
      continue;
    }
    if (!in_table) continue;
    if (line.rfind("|", 0) != 0) break;
    const std::string first = line.substr(1, line.find('|', 1) - 1);
    const std::regex name("`([^`]+)`");
    for (std::sregex_iterator m(first.begin(), first.end(), name), end; m != end; ++m) names.push_back((*m)[1]);
  }
  return names;
}

TEST(MeasuresTest, DocsTableListsEveryMeasureInOrder) {
  std::vector<std::string> registered;
  for (const Measure& m : measures()) registered.push_back(m.name);
  EXPECT_EQ(documented_columns(), registered);
}

TEST(MeasuresTest, NamesAreUniqueAndEveryEntryIsDescribed) {
  std::set<std::string> seen;
  for (const Measure& m : measures()) {
    EXPECT_TRUE(seen.insert(m.name).second) << m.name;
    EXPECT_STRNE(m.description, "") << m.name;
  }
}

TEST(MeasuresTest, FieldsAndJsonSayNoneAsEmptyAndNull) {
  EXPECT_EQ(measure_field(MeasureValue()), "");
  EXPECT_EQ(measure_json(MeasureValue()), nullptr);
  EXPECT_EQ(measure_field(MeasureValue(0.1)), "0.1");
  EXPECT_EQ(measure_field(MeasureValue(12LL)), "12");
  EXPECT_EQ(measure_field(MeasureValue(true)), "1");
  EXPECT_EQ(measure_field(MeasureValue(false)), "0");
  EXPECT_EQ(measure_json(MeasureValue(false)), false);
  EXPECT_EQ(measure_field(MeasureValue(std::string("a;b"))), "a;b");
}

}  // namespace
}  // namespace cot
