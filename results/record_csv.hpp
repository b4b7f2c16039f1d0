// CSV for the flat records of records.hpp: the header is the field list's
// names and a row its values, as visitors over visit_fields, so that a
// column cannot be written without its name. Text is quoted (RFC 4180),
// numbers carry 17 significant digits. Header-only, like records.hpp.
#pragma once

#include <cmath>
#include <sstream>
#include <string>
#include <type_traits>

namespace hst::record {

namespace detail {

struct CsvHeader {
  std::string line;

  template <typename Value>
  void field(const char* key, Value&) {
    if (!line.empty()) line += ',';
    line += key;
  }
};

struct CsvRow {
  std::ostringstream line;
  bool first = true;

  CsvRow() { line.precision(17); }

  template <typename Value>
  void field(const char*, Value& value) {
    if (!first) line << ',';
    first = false;
    if constexpr (std::is_same_v<Value, std::string>) {
      line << '"';
      for (const char c : value) line << (c == '"' ? "\"\"" : std::string(1, c));
      line << '"';
    } else if constexpr (std::is_floating_point_v<Value>) {
      if (std::isfinite(value)) line << value;  // empty: not a number
    } else {
      line << value;
    }
  }
};

}  // namespace detail

template <typename Record>
std::string csv_header() {
  Record record{};
  detail::CsvHeader header;
  record.visit_fields(header);
  return header.line + "\n";
}

template <typename Record>
std::string csv_row(Record record) {  // a copy: visit_fields hands out references
  detail::CsvRow row;
  record.visit_fields(row);
  return row.line.str() + "\n";
}

}  // namespace hst::record
