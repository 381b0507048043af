#include "app/common/csv.h"

#include <cmath>
#include <stdexcept>
#include <streambuf>
#include <utility>

#include "app/common/atomic_file.h"
#include "app/common/number_text.h"

namespace cot {

namespace {

// An ostream's buffer that hands its text to a TextSink in pieces of about
// kPieceBytes, and the rest on sync().
class SinkBuffer : public std::streambuf {
 public:
  explicit SinkBuffer(const TextSink& sink) : sink_(sink) {}

 protected:
  int_type overflow(int_type c) override {
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    text_ += traits_type::to_char_type(c);
    if (text_.size() >= kPieceBytes) sync();
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    text_.append(s, static_cast<std::size_t>(n));
    if (text_.size() >= kPieceBytes) sync();
    return n;
  }
  int sync() override {
    sink_(text_);
    text_.clear();
    return 0;
  }

 private:
  static constexpr std::size_t kPieceBytes = 1 << 18;
  const TextSink& sink_;
  std::string text_;
};

}  // namespace

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  quoted += '"';
  return quoted;
}

std::string csv_number(double x) {
  if (std::isnan(x)) return "";
  return round_trip_number_text(x);
}

std::string csv_number(std::optional<double> x) { return x ? csv_number(*x) : ""; }

std::string csv_record(const std::vector<std::string>& fields) {
  std::string record;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) record += ',';
    record += csv_field(fields[i]);
  }
  return record + "\n";
}

std::vector<std::string> split_csv_record(std::string_view line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c != '"') {
        fields.back() += c;
      } else if (i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else {
        quoted = false;
      }
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c == '"' && fields.back().empty()) {
      quoted = true;
    } else {
      fields.back() += c;
    }
  }
  if (quoted) throw std::invalid_argument("a quoted field does not end");
  return fields;
}

CsvWriter::CsvWriter(std::ostream& out, std::vector<std::string> header) : out_(out), column_count_(header.size()) {
  out_ << csv_record(header);
}

void CsvWriter::row(const std::vector<std::string>& fields) {
  if (fields.size() != column_count_)
    throw std::invalid_argument("a CSV row of " + std::to_string(fields.size()) + " fields under a header of " +
                                std::to_string(column_count_));
  out_ << csv_record(fields);
}

void write_csv_atomically(const std::filesystem::path& target, std::vector<std::string> header,
                          const std::function<void(CsvWriter&)>& write_rows) {
  write_text_atomically(target, [&](const TextSink& sink) {
    SinkBuffer buffer(sink);
    std::ostream out(&buffer);
    CsvWriter writer(out, std::move(header));
    write_rows(writer);
    out.flush();
  });
}

}  // namespace cot
