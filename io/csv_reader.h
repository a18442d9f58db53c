#ifndef TAGFLEET_IO_CSV_READER_H_
#define TAGFLEET_IO_CSV_READER_H_

#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "io/text_file.h"
#include "io/value_ranges.h"

namespace tagfleet::io {

// Splits one CSV line into fields. Fields are trimmed of spaces and tabs; a field may be quoted
// with '"' (RFC 4180, "" for a quote character, no line breaks inside). Returns an error
// message, or an empty string on success.
std::string SplitCsvLine(std::string_view line, std::vector<std::string>& fields);

// Reads a CSV text whose first content line is a header. Columns are found by name, so files
// with extra or reordered columns work; blank lines and '#' comment lines are skipped. A line
// longer than kMaxLineBytes is refused before it is split. Every error names the file, the line
// and, where there is one, the field.
class CsvReader {
 public:
  // `text` must outlive the reader. `file_name` is used in messages only.
  CsvReader(std::string_view text, std::string file_name);

  // Reads the header row; every name in `required_columns` must appear exactly once.
  [[nodiscard]] Status ReadHeader(const std::vector<std::string>& required_columns);
  // Advances to the next data row: true if there is one, false at the end of the text. A row
  // whose field count differs from the header's is an error.
  [[nodiscard]] StatusOr<bool> NextRow();

  int line() const;
  const std::string& file_name() const { return file_name_; }
  // The current row's value of required column `index` (position in `required_columns`).
  const std::string& Field(size_t index) const;
  const std::string& ColumnName(size_t index) const { return required_columns_[index]; }
  // The field parsed as a finite number, or an error naming it.
  [[nodiscard]] StatusOr<double> FiniteDouble(size_t index) const;
  // The field parsed as a finite number within the range of `kind` (value_ranges.h).
  [[nodiscard]] StatusOr<double> RangedDouble(size_t index, ValueKind kind) const;
  // An error about required column `index` on the current line.
  Status Error(size_t index, std::string_view message) const;

 private:
  LineCursor cursor_;
  std::string file_name_;
  std::vector<std::string> required_columns_;
  std::vector<size_t> column_positions_;
  size_t header_field_count_ = 0;
  std::vector<std::string> fields_;
};

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_CSV_READER_H_
