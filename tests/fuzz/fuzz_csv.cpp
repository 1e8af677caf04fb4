// libFuzzer target for the CSV reader (granum/io/csv_table.hpp). Contract checked: CsvTable::parse either succeeds
// or throws CsvError; on success every row has one cell per header column, every cell has a source position, and
// every accessor either returns or throws CsvError. Anything else (another exception, a sanitizer report, a hang) is
// a finding.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "granum/io/csv_table.hpp"

using granum::io::CsvError;
using granum::io::CsvTable;

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_csv: %s\n", what);
  std::abort();
}

void exercise(const CsvTable& t) {
  for (std::size_t r = 0; r < t.rows(); ++r) {
    for (std::size_t c = 0; c < t.cols(); ++c) {
      (void)t.cell(r, c);
      if (t.line_of(r) == 0 || t.column_of(r, c) == 0) fail("a cell without a 1-based source position");
      try {
        (void)t.number(r, c);
      } catch (const CsvError&) {
      }
    }
  }
  for (const auto& h : t.header()) {
    if (!t.has_column(h)) fail("has_column() is false for a header name");
    try {
      (void)t.numeric_column(h);
    } catch (const CsvError&) {
    }
    (void)t.string_column(h);
  }
  // A name that is not a header (the fuzzer does find the literal below and puts it in a header: check first).
  const std::string missing = "\x01no such column\x02";
  if (!t.has_column(missing)) {
    try {
      (void)t.column_index(missing);
      fail("column_index() of a missing column did not throw");
    } catch (const CsvError&) {
    }
  }
  if (t.rows() > 0 && t.cols() > 0) (void)t.error_at(0, 0, "fuzz").what();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  double d = 0;
  (void)granum::io::parse_double(text, d);
  try {
    exercise(CsvTable::parse(text, "fuzz.csv"));
  } catch (const CsvError& e) {
    const std::string w = e.what();
    if (w.rfind("fuzz.csv:", 0) != 0) fail("CsvError message does not start with the source name");
  }
  return 0;
}
