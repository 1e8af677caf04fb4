#pragma once
// One-way analysis of variance (the paper's Table 2: angle of repose per drum material), Excel "Anova: Single
// Factor" layout: between groups, within groups, total; F, p and F crit.
#include <string>
#include <vector>

namespace granum::study {

struct GroupSummary {
  std::string name;
  int count = 0;
  double sum = 0, mean = 0, variance = 0;  // sample variance (n - 1)
};

struct OneWayAnova {
  std::vector<GroupSummary> groups;  // in order of first appearance
  double ss_between = 0, ss_within = 0, ss_total = 0;
  double df_between = 0, df_within = 0, df_total = 0;
  double ms_between = 0, ms_within = 0;
  double f = 0, p = 0, f_crit = 0, alpha = 0.05;
};

// Groups the observations by label. Throws std::invalid_argument with fewer than 2 groups, sizes that differ,
// or no within-group degrees of freedom.
OneWayAnova oneway_anova(const std::vector<std::string>& group, const std::vector<double>& y, double alpha = 0.05);

}  // namespace granum::study
