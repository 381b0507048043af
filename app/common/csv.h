#pragma once
// Tables as CSV, for MATLAB, Python or a spreadsheet: the trajectory export
// and the campaign's results. Fields are quoted as RFC 4180 says (a field with
// a comma, a double quote, CR or LF is quoted, its quotes doubled); records
// end in "\n" rather than RFC 4180's "\r\n", which every reader we target
// accepts and which keeps the files diffable. Numbers are in shortest
// round-trip form, so a number read back is the double that was written.

#include <filesystem>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace cot {

// `text` as one CSV field: as it is, or in double quotes with its quotes doubled.
std::string csv_field(std::string_view text);

// `x` in shortest round-trip form ("0.3", "1e-09", "-2"); the empty field, "no
// value", for NaN (how columns in memory hold a missing number, like a null V)
// and for nullopt; "inf" and "-inf" for the infinities.
std::string csv_number(double x);
std::string csv_number(std::optional<double> x);

// One record of `fields` (each quoted where needed) with its newline.
std::string csv_record(const std::vector<std::string>& fields);
// The fields of one record as csv_record writes it (without its newline),
// unquoted. @throws std::invalid_argument for a quoted field that does not end.
std::vector<std::string> split_csv_record(std::string_view record);

// Writes a header, then rows with the header's field count.
class CsvWriter {
 public:
  // Writes `header` (quoted where needed) to `out`.
  CsvWriter(std::ostream& out, std::vector<std::string> header);

  // Writes one record; each field is quoted where needed, so pass numbers as
  // csv_number gives them. @throws std::invalid_argument when the count of
  // fields is not the header's (a caller's mistake, caught before any of it
  // is written).
  void row(const std::vector<std::string>& fields);

  std::size_t column_count() const { return column_count_; }

 private:
  std::ostream& out_;
  std::size_t column_count_;
};

// Writes a CSV file at `target` atomically (atomic_file.h): `write_rows` gets a
// writer whose header is written, and its rows stream into a temporary file
// that is renamed to `target` once they are all written; a file of many
// megabytes never sits whole in memory. If `write_rows` throws, nothing is
// left behind and the exception passes on.
// @throws std::runtime_error naming the file and the system's reason when it
// cannot be written.
void write_csv_atomically(const std::filesystem::path& target, std::vector<std::string> header,
                          const std::function<void(CsvWriter&)>& write_rows);

}  // namespace cot
