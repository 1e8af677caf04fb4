#include "granum/study/oneway_anova.hpp"

#include <cmath>
#include <stdexcept>

#include "granum/study/distributions.hpp"

namespace granum::study {

OneWayAnova oneway_anova(const std::vector<std::string>& group, const std::vector<double>& y, double alpha) {
  if (group.size() != y.size()) throw std::invalid_argument("oneway_anova: one group label per observation");
  OneWayAnova a;
  a.alpha = alpha;
  std::vector<std::size_t> idx(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i])) throw std::invalid_argument("oneway_anova: non-finite observation");
    std::size_t g = 0;
    while (g < a.groups.size() && a.groups[g].name != group[i]) ++g;
    if (g == a.groups.size()) a.groups.push_back(GroupSummary{group[i]});
    idx[i] = g;
    a.groups[g].count += 1;
    a.groups[g].sum += y[i];
  }
  if (a.groups.size() < 2) throw std::invalid_argument("oneway_anova: at least two groups are needed");
  double grand = 0;
  for (double v : y) grand += v;
  grand /= static_cast<double>(y.size());
  for (auto& g : a.groups) g.mean = g.sum / g.count;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double d = y[i] - a.groups[idx[i]].mean;
    a.groups[idx[i]].variance += d * d;
    a.ss_within += d * d;
    a.ss_total += (y[i] - grand) * (y[i] - grand);
  }
  for (auto& g : a.groups) {
    a.ss_between += g.count * (g.mean - grand) * (g.mean - grand);
    g.variance = g.count > 1 ? g.variance / (g.count - 1) : std::nan("");
  }
  a.df_between = static_cast<double>(a.groups.size() - 1);
  a.df_total = static_cast<double>(y.size() - 1);
  a.df_within = a.df_total - a.df_between;
  if (a.df_within <= 0) throw std::invalid_argument("oneway_anova: no replicates within groups");
  a.ms_between = a.ss_between / a.df_between;
  a.ms_within = a.ss_within / a.df_within;
  a.f = a.ms_between / a.ms_within;
  a.p = f_pvalue(a.f, a.df_between, a.df_within);
  a.f_crit = f_critical(alpha, a.df_between, a.df_within);
  return a;
}

}  // namespace granum::study
