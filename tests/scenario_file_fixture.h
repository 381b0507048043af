#pragma once
// The fixture of the tests of scenario keys: a folder of its own per test
// for the files, loading a document, and the check that a bad one fails
// naming the file and every given part of the message.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

#include "app/common/json_node.h"
#include "app/scenario/scenario_file.h"

namespace cot::test {

class ScenarioFileFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    // The process id too: test runs of two checkouts at once share the folder.
    dir_ = std::filesystem::temp_directory_path() / ("cotransport-" + std::string(info->test_suite_name()) + "-" +
                                                     info->name() + "-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const std::string& name, const std::string& text) {
    const auto path = dir_ / name;
    std::ofstream(path) << text;
    return path;
  }
  std::filesystem::path write(const nlohmann::json& document) { return write("s.json", document.dump()); }
  Scenario load(const nlohmann::json& document) { return load_checked(write(document)); }

  // What a file goes through before a run: the reader's checks, and those a
  // suite adds (the obstacles' start-of-run check).
  virtual Scenario load_checked(const std::filesystem::path& file) { return load_scenario(file); }

  // Loading must fail with a message naming the file and holding every one of `parts`.
  void expect_error(const nlohmann::json& document, std::initializer_list<std::string> parts) {
    expect_error_text(document.dump(), parts);
  }
  void expect_error_text(const std::string& text, std::initializer_list<std::string> parts) {
    const auto file = write("s.json", text);
    try {
      load_checked(file);
      FAIL() << "no error for " << text.substr(0, 300);
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(file.string()), std::string::npos) << message;
      for (const auto& part : parts)
        EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
    }
  }

  std::filesystem::path dir_;
};

}  // namespace cot::test
