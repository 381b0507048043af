// CSV tables: RFC 4180 quoting, numbers that read back exactly, atomic files.

#include "app/common/csv.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace cot {
namespace {

namespace fs = std::filesystem;

TEST(CsvTest, QuotesFieldsOnlyWhereRfc4180Requires) {
  EXPECT_EQ(csv_field("robot0_force_x_N"), "robot0_force_x_N");
  EXPECT_EQ(csv_field(""), "");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_field("cr\r"), "\"cr\r\"");
  EXPECT_EQ(csv_field(" spaces stay "), " spaces stay ");
}

TEST(CsvTest, ARecordSplitsBackIntoItsFields) {
  const std::vector<std::string> fields = {"plain", "", "a,b", "say \"hi\"", "two\nlines", "0.3"};
  const std::string record = csv_record(fields);
  ASSERT_EQ(record.back(), '\n');
  EXPECT_EQ(record, "plain,,\"a,b\",\"say \"\"hi\"\"\",\"two\nlines\",0.3\n");
  EXPECT_EQ(split_csv_record(std::string_view(record).substr(0, record.size() - 1)), fields);
  EXPECT_THROW(split_csv_record("a,\"open"), std::invalid_argument);
}

TEST(CsvTest, NumbersAreShortestRoundTripAndNoValueIsEmpty) {
  EXPECT_EQ(csv_number(0.3), "0.3");
  EXPECT_EQ(csv_number(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(csv_number(-2.0), "-2");
  EXPECT_EQ(csv_number(1e-9), "1e-09");
  EXPECT_EQ(csv_number(0.0), "0");
  EXPECT_EQ(csv_number(std::nan("")), "");
  EXPECT_EQ(csv_number(std::optional<double>()), "");
  EXPECT_EQ(csv_number(std::optional<double>(2.5)), "2.5");
  EXPECT_EQ(csv_number(std::numeric_limits<double>::infinity()), "inf");
  // Round trip, exactly: strtod of the text is the same double.
  for (const double x : {1.0 / 3.0, 6.02214076e23, -1.2345678901234567e-300, 0.000001, 123456.789}) {
    EXPECT_EQ(std::strtod(csv_number(x).c_str(), nullptr), x) << csv_number(x);
  }
}

TEST(CsvTest, WritesHeaderThenRowsAndRefusesARowOfAnotherWidth) {
  std::ostringstream out;
  CsvWriter writer(out, {"t_s", "note, with comma"});
  writer.row({csv_number(0.5), "plain"});
  writer.row({csv_number(std::nan("")), "\"quoted\""});
  EXPECT_THROW(writer.row({"1"}), std::invalid_argument);
  EXPECT_EQ(out.str(), "t_s,\"note, with comma\"\n0.5,plain\n,\"\"\"quoted\"\"\"\n");
  EXPECT_EQ(writer.column_count(), 2U);
}

class CsvFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cotransport-csv-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

std::string file_text(const fs::path& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST_F(CsvFileTest, WritesAFileAtomicallyInPieces) {
  // Enough rows to pass several of the pieces the sink gets (256 KiB each).
  constexpr int kRows = 60000;
  write_csv_atomically(dir_ / "big.csv", {"k", "x"}, [](CsvWriter& w) {
    for (int k = 0; k < kRows; ++k) w.row({std::to_string(k), csv_number(k * 0.1)});
  });
  std::ostringstream expected;
  CsvWriter writer(expected, {"k", "x"});
  for (int k = 0; k < kRows; ++k) writer.row({std::to_string(k), csv_number(k * 0.1)});
  EXPECT_EQ(file_text(dir_ / "big.csv"), expected.str());
  EXPECT_GT(expected.str().size(), 3U << 18);
}

TEST_F(CsvFileTest, LeavesNothingWhenTheRowsFail) {
  EXPECT_THROW(write_csv_atomically(dir_ / "bad.csv", {"a"},
                                    [](CsvWriter& w) {
                                      w.row({"1"});
                                      throw std::runtime_error("row 2 is bad");
                                    }),
               std::runtime_error);
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(CsvFileTest, NamesTheFileWhenItsFolderIsMissing) {
  const fs::path target = dir_ / "missing" / "a.csv";
  try {
    write_csv_atomically(target, {"a"}, [](CsvWriter&) {});
    FAIL() << "wrote into a missing folder";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cot
