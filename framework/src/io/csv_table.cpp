// CSV parsing as a single pass state machine so that every cell keeps its source line and column: error messages
// can then point at the exact cell ("file:line:column: error: ...").
#include "granum/io/csv_table.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace granum::io {

CsvError::CsvError(std::string file, std::size_t line, std::size_t column, const std::string& message)
    : std::runtime_error(fmt::format("{}:{}:{}: error: {}", file, line, column, message)),
      file_(std::move(file)), line_(line), column_(column), message_(message) {}

CsvError::~CsvError() = default;

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

struct Record {
  std::vector<std::string> fields;
  std::vector<std::size_t> columns;
  std::size_t line = 0;
};

// Splits the text into records. Quoted fields may contain separators, doubled quotes and line breaks.
std::vector<Record> split_records(std::string_view text, const std::string& source) {
  std::vector<Record> records;
  std::size_t i = 0, line = 1, col = 1;
  const std::size_t n = text.size();
  // Skip a UTF-8 byte order mark: spreadsheet exports often start with one.
  if (n >= 3 && static_cast<unsigned char>(text[0]) == 0xEF && static_cast<unsigned char>(text[1]) == 0xBB &&
      static_cast<unsigned char>(text[2]) == 0xBF) {
    i = 3;
  }
  while (i < n) {
    // Start of a record: skip blank and comment lines.
    if (text[i] == '\n' || text[i] == '\r') {
      if (text[i] == '\r' && i + 1 < n && text[i + 1] == '\n') ++i;
      ++i; ++line; col = 1;
      continue;
    }
    if (text[i] == '#') {
      while (i < n && text[i] != '\n') ++i;
      continue;
    }
    Record rec;
    rec.line = line;
    bool end_of_record = false;
    while (!end_of_record) {
      std::string field;
      rec.columns.push_back(col);
      // Leading blanks before an opening quote are tolerated.
      std::size_t j = i, jc = col;
      while (j < n && (text[j] == ' ' || text[j] == '\t')) { ++j; ++jc; }
      if (j < n && text[j] == '"') {
        const std::size_t qline = line, qcol = jc;
        i = j + 1; col = jc + 1;
        bool closed = false;
        while (i < n) {
          char c = text[i];
          if (c == '"') {
            if (i + 1 < n && text[i + 1] == '"') { field += '"'; i += 2; col += 2; continue; }
            ++i; ++col; closed = true;
            break;
          }
          if (c == '\n') { ++line; col = 1; field += c; ++i; continue; }
          field += c; ++i; ++col;
        }
        if (!closed) throw CsvError(source, qline, qcol, "unterminated quoted field");
        while (i < n && (text[i] == ' ' || text[i] == '\t')) { ++i; ++col; }
        if (i < n && text[i] != ',' && text[i] != '\n' && text[i] != '\r')
          throw CsvError(source, line, col, fmt::format("unexpected character '{}' after closing quote", text[i]));
      } else {
        while (i < n && text[i] != ',' && text[i] != '\n' && text[i] != '\r') {
          if (text[i] == '"') throw CsvError(source, line, col, "quote inside an unquoted field");
          field += text[i]; ++i; ++col;
        }
        field = std::string(trim(field));
      }
      rec.fields.push_back(std::move(field));
      if (i < n && text[i] == ',') { ++i; ++col; continue; }
      end_of_record = true;
      if (i < n && text[i] == '\r') ++i;
      if (i < n && text[i] == '\n') ++i;
      ++line; col = 1;
    }
    records.push_back(std::move(rec));
  }
  return records;
}

}  // namespace

bool parse_double(std::string_view text, double& out) {
  text = trim(text);
  if (text.empty()) return false;
  if (text.front() == '+') text.remove_prefix(1);
  const char* b = text.data();
  const char* e = b + text.size();
  auto [p, ec] = std::from_chars(b, e, out);
  return ec == std::errc() && p == e;
}

CsvTable CsvTable::parse(std::string_view text, std::string source) {
  CsvTable t;
  t.source_ = std::move(source);
  auto records = split_records(text, t.source_);
  if (records.empty()) throw CsvError(t.source_, 1, 1, "empty table: expected a header row");
  t.header_ = records.front().fields;
  t.header_line_ = records.front().line;
  for (std::size_t c = 0; c < t.header_.size(); ++c) {
    if (t.header_[c].empty())
      throw CsvError(t.source_, t.header_line_, records.front().columns[c], fmt::format("empty name of column {}", c + 1));
    for (std::size_t d = 0; d < c; ++d)
      if (t.header_[d] == t.header_[c])
        throw CsvError(t.source_, t.header_line_, records.front().columns[c],
                       fmt::format("duplicate column name '{}'", t.header_[c]));
  }
  for (std::size_t r = 1; r < records.size(); ++r) {
    auto& rec = records[r];
    if (rec.fields.size() != t.header_.size()) {
      // Point at the first extra cell, or just past the last cell when cells are missing.
      const std::size_t col = rec.fields.size() > t.header_.size()
                                  ? rec.columns[t.header_.size()]
                                  : rec.columns.back() + rec.fields.back().size();
      throw CsvError(t.source_, rec.line, col,
                     fmt::format("ragged row: {} cells, but the header has {} columns", rec.fields.size(),
                                 t.header_.size()));
    }
    t.cells_.push_back(std::move(rec.fields));
    t.lines_.push_back(rec.line);
    t.cols_.push_back(std::move(rec.columns));
  }
  return t;
}

CsvTable CsvTable::read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CsvError(path.string(), 1, 1, "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path.string());
}

bool CsvTable::has_column(std::string_view name) const {
  for (const auto& h : header_)
    if (h == name) return true;
  return false;
}

std::size_t CsvTable::column_index(std::string_view name) const {
  for (std::size_t c = 0; c < header_.size(); ++c)
    if (header_[c] == name) return c;
  std::string present;
  for (const auto& h : header_) { if (!present.empty()) present += ", "; present += h; }
  throw CsvError(source_, header_line_, 1, fmt::format("missing column '{}' (columns: {})", name, present));
}

const std::string& CsvTable::cell(std::size_t row, std::size_t col) const {
  if (row >= cells_.size() || col >= header_.size())
    throw CsvError(source_, header_line_, 1, fmt::format("cell ({}, {}) out of range", row, col));
  return cells_[row][col];
}

double CsvTable::number(std::size_t row, std::size_t col) const {
  const std::string& s = cell(row, col);
  double v = 0;
  if (!parse_double(s, v))
    throw error_at(row, col, s.empty() ? fmt::format("empty cell in numeric column '{}'", header_[col])
                                       : fmt::format("'{}' in column '{}' is not a number", s, header_[col]));
  return v;
}

std::vector<double> CsvTable::numeric_column(std::string_view name) const {
  const std::size_t c = column_index(name);
  std::vector<double> out(rows());
  for (std::size_t r = 0; r < rows(); ++r) out[r] = number(r, c);
  return out;
}

std::vector<std::string> CsvTable::string_column(std::string_view name) const {
  const std::size_t c = column_index(name);
  std::vector<std::string> out(rows());
  for (std::size_t r = 0; r < rows(); ++r) out[r] = cells_[r][c];
  return out;
}

CsvError CsvTable::error_at(std::size_t row, std::size_t col, const std::string& message) const {
  return CsvError(source_, lines_.at(row), cols_.at(row).at(col), message);
}

}  // namespace granum::io
