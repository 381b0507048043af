// JSON input read exactly, by the one function every reader uses
// (read_json_file): repeated keys, numbers beyond double range, nesting
// beyond kMaxJsonDepth, files that are not regular or too large, all errors
// that name the file and the key path; control characters in messages escaped.
// Scenarios and trajectories are both checked, as users meet them.

#include <gtest/gtest.h>

#include <fstream>

#include "app/common/json_node.h"
#include "app/scenario/scenario_file.h"
#include "app/simulation/simulate.h"
#include "app/trajectory/trajectory_json.h"
#include "app/trajectory/trajectory_reader.h"
#include "test_support.h"

namespace cot {
namespace {

class JsonInputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        std::filesystem::temp_directory_path() /
        ("cotransport-json-input-test-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const std::string& name, const std::string& text) {
    const auto path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  // `read` must throw an InputError whose message holds `file` and every one of `parts`.
  template <class Read>
  void expect_error(Read read, const std::filesystem::path& file, std::initializer_list<std::string> parts) {
    try {
      read(file);
      ADD_FAILURE() << "no error reading " << file;
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(file.string() + ": "), std::string::npos) << message;
      for (const auto& part : parts) EXPECT_NE(message.find(part), std::string::npos) << part << " not in: " << message;
    }
  }
  void expect_json_error(const std::string& text, std::initializer_list<std::string> parts) {
    expect_error([](const std::filesystem::path& f) { read_json_file(f.string()); }, write("doc.json", text), parts);
  }

  std::filesystem::path dir_;
};

const auto kLoadScenario = [](const std::filesystem::path& f) { load_scenario(f); };
const auto kReadTrajectory = [](const std::filesystem::path& f) { read_trajectory_file(f); };

TEST_F(JsonInputTest, RepeatedKeyIsAnErrorNamingItsPath) {
  expect_json_error(R"({"a": 1, "a": 1})", {"a: duplicate key"});
  expect_json_error(R"({"a": [{"b": {"c": 1, "d": 2, "c": 3}}]})", {"a[0].b.c: duplicate key"});
  // The same key in different objects is fine.
  EXPECT_NO_THROW(read_json_file(write("ok.json", R"({"a": {"c": 1}, "b": {"c": 1}})").string()));
}

TEST_F(JsonInputTest, NumberBeyondDoubleRangeIsAnErrorNamingItsPath) {
  expect_json_error(R"({"kp": 1e999})", {"kp: must be a number within double range", "1e999"});
  expect_json_error(R"({"x": [0, -1e999]})", {"x[1]: must be a number within double range", "-1e999"});
  expect_json_error("{\"big\": 1" + std::string(400, '0') + "}", {"big: must be a number within double range"});
  expect_json_error("-1e400", {"(document): must be a number within double range"});
  // Integers too large for 64 bits but within double range are numbers.
  const nlohmann::json ok = read_json_file(write("ok.json", "{\"n\": 1" + std::string(30, '0') + "}").string());
  EXPECT_DOUBLE_EQ(ok["n"].get<double>(), 1e30);
}

TEST_F(JsonInputTest, NestingIsBoundedAndReportedWithItsPath) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  expect_json_error(deep, {"nested deeper than 64"});
  expect_json_error(R"({"title": )" + deep + "}", {"title[0][0][0]", "nested deeper than 64"});
  // 64 levels are read.
  const std::string limit = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
  EXPECT_NO_THROW(read_json_file(write("ok.json", limit).string()));
}

TEST_F(JsonInputTest, OnlyRegularFilesWithinTheSizeLimitAreRead) {
  expect_error([](const std::filesystem::path& f) { read_json_file(f.string()); }, "/dev/zero", {"not a regular file"});
  expect_error([](const std::filesystem::path& f) { read_json_file(f.string()); }, dir_, {"not a regular file"});
  const auto huge = write("huge.json", "");
  std::filesystem::resize_file(huge, kMaxJsonFileBytes + 1);  // sparse: costs no disk
  expect_error([](const std::filesystem::path& f) { read_json_file(f.string()); }, huge,
               {"more than the limit of " + std::to_string(kMaxJsonFileBytes)});
}

TEST_F(JsonInputTest, ControlCharactersInMessagesAreEscaped) {
  nlohmann::json doc = test::box_scenario();
  doc["payload"]["\x1b[31mred\x07"] = 1;
  const auto file = write("s.json", doc.dump());
  try {
    load_scenario(file);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("payload.\\x1b[31mred\\x07: unknown key"), std::string::npos) << message;
    for (const char c : message) EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20 || c == 0x7f) << message;
  }
  // C1 controls (U+009B is a terminal's CSI) and DEL too; other text stays.
  EXPECT_EQ(printable("a\u009b1m\x7f\n é"), "a\\x9b1m\\x7f\\x0a é");
}

// The probe's defect 20: a byte that is not UTF-8, such as a lone 0x9B (CSI
// to a terminal that reads 8-bit controls), reached the terminal raw.
TEST_F(JsonInputTest, BytesThatAreNotUtf8AreEscaped) {
  EXPECT_EQ(printable("a\x9b[31mb"), "a\\x9b[31mb");                 // a lone continuation byte
  EXPECT_EQ(printable("\xc3"), "\\xc3");                             // a cut sequence
  EXPECT_EQ(printable("\xc0\xaf"), "\\xc0\\xaf");                    // an overlong '/'
  EXPECT_EQ(printable("\xed\xa0\x80"), "\\xed\\xa0\\x80");           // a surrogate
  EXPECT_EQ(printable("\xf4\x90\x80\x80"), "\\xf4\\x90\\x80\\x80");  // above U+10FFFF
  EXPECT_EQ(printable("\xff"), "\\xff");
  EXPECT_EQ(printable("é → 😀 \u00a0"), "é → 😀 \u00a0");  // well-formed, printable: kept
  // A parse error quotes the bytes it read: escaped.
  const auto file = write("s.json", "{\"format\": \x9b}");
  try {
    read_json_file(file.string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("not valid JSON"), std::string::npos) << message;
    EXPECT_NE(message.find("\\x9b"), std::string::npos) << message;
    EXPECT_EQ(message.find('\x9b'), std::string::npos) << message;
  }
}

TEST_F(JsonInputTest, ScenariosAreReadExactly) {
  std::string text = test::box_scenario().dump();
  text.replace(text.find("\"kp\":0.5"), 8, "\"kp\":1e999");
  expect_error(kLoadScenario, write("s.json", text), {"controller.kp: must be a number within double range"});
  text = test::box_scenario().dump();
  text.replace(text.find("\"kd\":5.0"), 8, "\"kd\":5.0,\"kd\":6.0");
  expect_error(kLoadScenario, write("s.json", text), {"controller.kd: duplicate key"});
}

TEST_F(JsonInputTest, TrajectoriesAreReadExactly) {
  const Scenario s = parse_scenario(test::box_scenario(), test::scenarios_dir() / "inline.json");
  const MassProperties mass = compute_mass_properties(s);
  const auto path = write_trajectory_file(dir_, simulate(s, mass), s, mass);
  std::string text;
  {
    std::ifstream in(path);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::string duplicated = text;
  duplicated.insert(duplicated.find('{') + 1, "\"title\": \"first\", ");
  expect_error(kReadTrajectory, write("dup.trajectory.json", duplicated), {"title: duplicate key"});
  std::string overflowing = text;
  const auto t = overflowing.find("\"t\":");
  ASSERT_NE(t, std::string::npos);
  overflowing.insert(overflowing.find('[', t) + 1, "1e999,");
  expect_error(kReadTrajectory, write("big.trajectory.json", overflowing),
               {"frames.t[0]: must be a number within double range"});
}

}  // namespace
}  // namespace cot
