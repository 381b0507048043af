#pragma once
// Reading back the tables `cotransport export --csv` writes, for the tests.
// Their fields are names and numbers, which never need quotes, so a record is
// a line and a field ends at a comma; that no field was quoted is checked.

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

namespace cot::test {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  // The index of column `name`; a test failure (and the count of columns) where there is none.
  std::size_t column(const std::string& name) const {
    const auto at = std::find(header.begin(), header.end(), name);
    if (at == header.end()) ADD_FAILURE() << "no column " << name;
    return static_cast<std::size_t>(at - header.begin());
  }
};

inline CsvTable parse_csv(const std::string& text) {
  EXPECT_EQ(text.find('"'), std::string::npos) << "a field is quoted";
  CsvTable table;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::vector<std::string> fields;
    std::size_t start = 0;
    for (std::size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1)
      fields.push_back(line.substr(start, comma - start));
    fields.push_back(line.substr(start));
    if (table.header.empty())
      table.header = std::move(fields);
    else
      table.rows.push_back(std::move(fields));
  }
  return table;
}

}  // namespace cot::test
