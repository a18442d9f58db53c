#include "io/csv_reader.h"

#include <algorithm>

#include "io/number_format.h"
#include "io/parse_error.h"

namespace tagfleet::io {
namespace {

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsBlank(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsBlank(s.back())) s.remove_suffix(1);
  return s;
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string joined;
  for (const auto& name : names) {
    if (!joined.empty()) joined += ',';
    joined += name;
  }
  return joined;
}

}  // namespace

std::string SplitCsvLine(std::string_view line, std::vector<std::string>& fields) {
  fields.clear();
  size_t i = 0;
  while (true) {
    while (i < line.size() && IsBlank(line[i])) ++i;
    std::string field;
    if (i < line.size() && line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          closed = true;
          break;
        }
        field += line[i++];
      }
      if (!closed) {
        return "field " + std::to_string(fields.size() + 1) + ": unterminated quote";
      }
      while (i < line.size() && IsBlank(line[i])) ++i;
      if (i < line.size() && line[i] != ',') {
        return "field " + std::to_string(fields.size() + 1) + ": text after the closing quote";
      }
    } else {
      const size_t comma = line.find(',', i);
      const size_t end = comma == std::string_view::npos ? line.size() : comma;
      field = std::string(Trim(line.substr(i, end - i)));
      i = end;
    }
    fields.push_back(std::move(field));
    if (i >= line.size()) return {};
    ++i;  // The comma.
  }
}

CsvReader::CsvReader(std::string_view text, std::string file_name)
    : cursor_(text), file_name_(std::move(file_name)) {}

Status CsvReader::ReadHeader(const std::vector<std::string>& required_columns) {
  required_columns_ = required_columns;
  column_positions_.assign(required_columns.size(), 0);
  if (!cursor_.NextContentLine()) {
    return LineError(file_name_, std::max(cursor_.line_number(), 1),
                     "missing header row (expected columns " + JoinNames(required_columns) + ")");
  }
  TAGFLEET_RETURN_IF_ERROR(CheckLineLength(file_name_, cursor_.line_number(), cursor_.line()));
  std::vector<std::string> header;
  const std::string split_error = SplitCsvLine(cursor_.line(), header);
  if (!split_error.empty()) return LineError(file_name_, cursor_.line_number(), split_error);
  header_field_count_ = header.size();
  for (size_t c = 0; c < required_columns.size(); ++c) {
    int found = 0;
    for (size_t h = 0; h < header.size(); ++h) {
      if (header[h] == required_columns[c]) {
        column_positions_[c] = h;
        ++found;
      }
    }
    if (found == 0) {
      return FieldError(file_name_, cursor_.line_number(), required_columns[c],
                        "missing column in the header row");
    }
    if (found > 1) {
      return FieldError(file_name_, cursor_.line_number(), required_columns[c],
                        "column appears " + std::to_string(found) + " times in the header row");
    }
  }
  return Status::Ok();
}

StatusOr<bool> CsvReader::NextRow() {
  if (!cursor_.NextContentLine()) return false;
  TAGFLEET_RETURN_IF_ERROR(CheckLineLength(file_name_, cursor_.line_number(), cursor_.line()));
  const std::string split_error = SplitCsvLine(cursor_.line(), fields_);
  if (!split_error.empty()) return LineError(file_name_, cursor_.line_number(), split_error);
  if (fields_.size() != header_field_count_) {
    const std::string counts = "row has " + std::to_string(fields_.size()) +
                               " fields but the header has " + std::to_string(header_field_count_);
    if (fields_.size() < header_field_count_) {
      for (size_t c = 0; c < required_columns_.size(); ++c) {
        if (column_positions_[c] >= fields_.size()) {
          return FieldError(file_name_, cursor_.line_number(), required_columns_[c],
                            "missing value (" + counts + ")");
        }
      }
    }
    return LineError(file_name_, cursor_.line_number(), counts);
  }
  return true;
}

int CsvReader::line() const { return cursor_.line_number(); }

const std::string& CsvReader::Field(size_t index) const {
  return fields_.at(column_positions_.at(index));
}

StatusOr<double> CsvReader::FiniteDouble(size_t index) const {
  const std::string& text = Field(index);
  const ParsedDouble parsed = ParseFiniteDouble(text);
  if (parsed.error != NumberError::kNone) {
    return Error(index, DescribeNumberError(parsed.error, text));
  }
  return parsed.value;
}

StatusOr<double> CsvReader::RangedDouble(size_t index, ValueKind kind) const {
  TAGFLEET_ASSIGN_OR_RETURN(double value, FiniteDouble(index));
  const std::string range_error = CheckValueRange(value, kind);
  if (!range_error.empty()) return Error(index, range_error);
  return value;
}

Status CsvReader::Error(size_t index, std::string_view message) const {
  return FieldError(file_name_, cursor_.line_number(), required_columns_.at(index), message);
}

}  // namespace tagfleet::io
