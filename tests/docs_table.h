#pragma once
// The names a docs table lists: the backquoted names in the first cell of
// each row of the table that starts with `header` under the heading
// `section` of docs/<file>, in order. Tests hold the code's registries to them.

#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "test_support.h"

namespace cot::test {

inline std::vector<std::string> docs_table_names(const std::string& file, const std::string& section,
                                                 const std::string& header) {
  std::ifstream in(source_dir() / "docs" / file);
  std::string line;
  bool in_section = false, in_table = false;
  std::vector<std::string> names;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) in_section = line == section;
    if (!in_section) continue;
    if (line.rfind(header, 0) == 0) {
      in_table = true;
      continue;
    }
    if (!in_table) continue;
    if (line.rfind("|", 0) != 0) break;
    if (line.rfind("|---", 0) == 0) continue;
    const std::string first = line.substr(1, line.find('|', 1) - 1);
    const std::regex name("`([^`]+)`");
    for (std::sregex_iterator m(first.begin(), first.end(), name), end; m != end; ++m) names.push_back((*m)[1]);
  }
  return names;
}

}  // namespace cot::test
