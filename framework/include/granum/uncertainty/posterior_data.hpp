#pragma once
// Measured data for a posterior: the replicate rows of a CSV table that match a condition.
#include <string>
#include <utility>
#include <vector>

#include "granum/uncertainty/posterior_model.hpp"

namespace granum::uncertainty {

// Rows where every `where` column equals its value (numerically when both parse as numbers, so "90" matches
// "90.0"), summarised as an Observation of column `response`. Throws io::CsvError at the bad cell, or
// std::invalid_argument naming the file and the condition when fewer than two rows match.
Observation observation_from_csv(const std::string& path, const std::string& response,
                                 const std::vector<std::pair<std::string, std::string>>& where);

// "K=V,K2=V2" -> pairs (blanks trimmed). Throws std::invalid_argument naming `option` for an item without '='.
std::vector<std::pair<std::string, std::string>> parse_assignments(const std::string& text, const std::string& option);

}  // namespace granum::uncertainty
