// `granum study anova` as a library workflow.
#include "granum/study/anova_workflow.hpp"

#include <algorithm>
#include <optional>
#include <ostream>
#include <stdexcept>

#include <fmt/format.h>

#include "granum/io/csv_table.hpp"
#include "granum/study/fit_json.hpp"
#include "granum/study/oneway_anova.hpp"
#include "granum/study/report.hpp"
#include "study/workflow_files.hpp"

namespace granum::study {

using nlohmann::json;

namespace {

// The values of the `by` column in order of appearance; one empty value without it.
std::vector<std::string> by_values_of(const io::CsvTable& t, std::optional<std::size_t> bc) {
  std::vector<std::string> values;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const std::string v = bc ? t.cell(r, *bc) : "";
    if (std::find(values.begin(), values.end(), v) == values.end()) values.push_back(v);
  }
  return values;
}

}  // namespace

json run_anova(const AnovaRequest& rq, std::ostream& out) {
  const io::CsvTable t = io::CsvTable::read(rq.data);
  const std::size_t gc = t.column_index(rq.group);
  const std::size_t rc = t.column_index(rq.response);
  std::optional<std::size_t> bc;
  if (!rq.by.empty()) bc = t.column_index(rq.by);
  json result;
  result["source"] = rq.data;
  result["group"] = t.header()[gc];
  result["response"] = t.header()[rc];
  if (bc) result["by"] = t.header()[*bc];
  result["analyses"] = json::array();
  for (const auto& bv : by_values_of(t, bc)) {
    std::vector<std::string> g;
    std::vector<double> y;
    for (std::size_t r = 0; r < t.rows(); ++r) {
      if (bc && t.cell(r, *bc) != bv) continue;
      g.push_back(t.cell(r, gc));
      y.push_back(detail::finite_cell(t, r, rc));
    }
    OneWayAnova an;
    try {
      an = oneway_anova(g, y, rq.alpha);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("{}{}: {}", rq.data, bc ? " (" + t.header()[*bc] + " = " + bv + ")" : "", e.what()));
    }
    const std::string title = fmt::format("One-way ANOVA of {} by {}{}", t.header()[rc], t.header()[gc],
                                          bc ? fmt::format(" ({} = {})", t.header()[*bc], bv) : "");
    out << format_oneway_report(an, title) << "\n";
    json j = oneway_to_json(an);
    if (bc) j["by_value"] = bv;
    result["analyses"].push_back(j);
  }
  if (!rq.json.empty()) {
    granum::write_output_file(rq.json, result.dump(2) + "\n");
    out << "wrote " << rq.json << "\n";
  }
  return result;
}

}  // namespace granum::study
