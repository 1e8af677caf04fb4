#pragma once
// One-way ANOVA of a CSV table, as `granum study anova` does it: one analysis of the response by the group
// column, or one per value of a `by` column, printed and written to JSON.
#include <iosfwd>
#include <string>

#include <nlohmann/json.hpp>

namespace granum::study {

struct AnovaRequest {
  std::string data;             // CSV table
  std::string group, response;  // columns
  std::string by;               // one analysis per value of this column ("" for one analysis)
  double alpha = 0.05;
  std::string json;             // output, "" for none
};

// The reports go to `out`; returns the JSON (also written when the request names a file). Bad data throw
// io::CsvError or std::invalid_argument naming the file (and the `by` value).
nlohmann::json run_anova(const AnovaRequest& request, std::ostream& out);

}  // namespace granum::study
