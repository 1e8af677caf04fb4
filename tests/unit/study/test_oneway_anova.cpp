// One-way ANOVA: a textbook example, and the paper's Table 2 from Table 1.
#include <catch2/catch.hpp>

#include <string>

#include "granum/io/csv_table.hpp"
#include "granum/study/oneway_anova.hpp"
#include "print_check.hpp"

using namespace granum::study;

TEST_CASE("one-way ANOVA: Montgomery Example 3.1 (plasma etch rate vs RF power)", "[oneway]") {
  const std::vector<double> y{575, 542, 530, 539, 570, 565, 593, 590, 579, 610,
                              600, 651, 610, 637, 629, 725, 700, 715, 685, 710};
  std::vector<std::string> g;
  for (const char* p : {"160", "180", "200", "220"})
    for (int i = 0; i < 5; ++i) g.push_back(p);
  const OneWayAnova a = oneway_anova(g, y);
  // Montgomery Table 3.4: SS 66,870.55 / 5,339.20 / 72,209.75, df 3/16/19, MS 22,290.18 / 333.70, F0 = 66.80.
  CHECK(a.ss_between == Approx(66870.55).margin(0.005));
  CHECK(a.ss_within == Approx(5339.20).margin(0.005));
  CHECK(a.ss_total == Approx(72209.75).margin(0.005));
  CHECK(a.df_between == 3);
  CHECK(a.df_within == 16);
  CHECK(a.ms_between == Approx(22290.18).margin(0.005));
  CHECK(a.ms_within == Approx(333.70).margin(0.005));
  CHECK(a.f == Approx(66.80).margin(0.005));
  CHECK(a.p < 1e-8);
  CHECK(a.f_crit == Approx(3.2389).margin(1e-4));  // F(0.05; 3, 16)
  CHECK(a.groups[3].mean == Approx(707.0));
  CHECK_THROWS_AS(oneway_anova({"a", "a"}, {1, 2}), std::invalid_argument);
}

namespace {
OneWayAnova table1_anova(const std::string& tilt) {
  const auto t = granum::io::CsvTable::read(std::string(GRANUM_SHARE_DIR) + "/data/paper/table1_measured_aor.csv");
  std::vector<std::string> g;
  std::vector<double> y;
  for (std::size_t r = 0; r < t.rows(); ++r)
    if (t.string(r, "tilt_angle_deg") == tilt) {
      g.push_back(t.string(r, "material"));
      y.push_back(t.number(r, "aor_deg"));
    }
  return oneway_anova(g, y);
}
}  // namespace

TEST_CASE("Table 2 from Table 1: what the data give (the printed Table 2 is inconsistent)", "[paper][table2]") {
  const OneWayAnova a90 = table1_anova("90"), a45 = table1_anova("45");
  // README (independent calculation) for the printed Table 1 data.
  CHECK(a90.ss_between == Approx(79.51).margin(0.005));
  CHECK(a90.df_between == 3);
  CHECK(a90.ss_within == Approx(89.02).margin(0.005));
  CHECK(a90.df_within == 16);
  CHECK(a90.f == Approx(4.76).margin(0.005));
  CHECK(a90.p == Approx(0.015).margin(0.0005));
  CHECK(a90.p < 0.05);  // the material effect IS significant at 5 % in the printed data
  CHECK(a45.f == Approx(56.92).margin(0.005));
  CHECK(matches_print(a90.f_crit, "3.23"));  // F crit 3.2389, printed truncated
  CHECK(matches_print(a45.f_crit, "3.23"));

  // Documented inconsistency: the printed Table 2 does not come from the printed Table 1.
  const auto p = granum::io::CsvTable::read(std::string(GRANUM_SHARE_DIR) + "/data/paper/table2_oneway_anova_printed.csv");
  for (std::size_t r = 0; r < p.rows(); ++r) {
    const OneWayAnova& a = p.string(r, "tilt_angle_deg") == "90" ? a90 : a45;
    const std::string src = p.string(r, "source");
    INFO(p.string(r, "tilt_angle_deg") << " " << src);
    if (src == "Between Groups") {
      CHECK(matches_print(a.df_between, p.string(r, "df")));  // the degrees of freedom do agree
      CHECK_FALSE(matches_print(a.ss_between, p.string(r, "SS")));
      CHECK_FALSE(matches_print(a.f, p.string(r, "F")));
    } else if (src == "Within Groups") {
      CHECK(matches_print(a.df_within, p.string(r, "df")));
      CHECK_FALSE(matches_print(a.ss_within, p.string(r, "SS")));
    } else if (src == "Total") {
      CHECK_FALSE(matches_print(a.ss_total, p.string(r, "SS")));
    }
  }
  // In particular the printed 90° conclusion (F = 0.49, p = 0.68: "no material effect") is not what the data give.
  CHECK_FALSE(matches_print(a90.p, "0.68"));
}
