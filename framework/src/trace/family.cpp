// The multiplicity family of the candidates. Candidates whose signatures are the same vector up to scale are
// aliases on the design (A3 and AB2 on a CCD: both reduce to the same pattern once the quadratic is fitted; log,
// sqrt and boxcox at their common off value): on these data they are one hypothesis with one test statistic, so
// they are one member of the family. The members that remain are still correlated: every candidate that is a
// function of the factors lives in the few dimensions the declared model leaves to lack of fit (3 on the 13-run
// CCD with a quadratic), so Holm's correction, which assumes nothing, would charge for more tests than the data
// can hold. The correction is the step-down min-p (Westfall and Young): under the declared model each member's
// score is z_g = v_g'e / sigma with v_g its unit signature, jointly normal with correlation v_g'v_h; a member's
// adjusted p is the chance that the smallest p of the members not yet rejected is at most its own.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <numeric>
#include <random>
#include <utility>

#include <Eigen/Eigenvalues>

#include "granum/core/types.hpp"

#include "trace/robust_internal.hpp"

namespace granum::trace::detail {

namespace {
// Cosine without centring: signatures are already orthogonal to the declared columns (the intercept included).
double cosine(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double den = a.norm() * b.norm();
  return den > 0 ? a.dot(b) / den : 0.0;
}

// Box-Muller on the raw 53-bit output: the same draws with every standard library.
double family_gauss(std::mt19937_64& rng) {
  auto u = [&] { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; };
  return std::sqrt(-2.0 * std::log(u())) * std::cos(2.0 * M_PI * u());
}

// The standard normal draws xi of every family of k members (k x draws, one draw per column) from the fixed seed:
// the correction is a deterministic function of the design. They do not depend on the signatures, so they are
// drawn once per process and size (a rate test or a campaign traces thousands of data sets of one family size).
std::shared_ptr<const Eigen::MatrixXd> standard_draws(long k, int draws) {
  static std::mutex mutex;
  static std::map<std::pair<long, int>, std::shared_ptr<const Eigen::MatrixXd>> drawn;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& d = drawn[{k, draws}];
  if (!d) {
    std::mt19937_64 rng(20240611);
    auto xi = std::make_shared<Eigen::MatrixXd>(k, draws);
    for (int r = 0; r < draws; ++r)
      for (long j = 0; j < k; ++j) (*xi)(j, r) = family_gauss(rng);
    d = std::move(xi);
  }
  return d;
}

}  // namespace

std::vector<std::vector<std::size_t>> group_aliases(std::vector<CandidateResult>& c, double alias_cos) {
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < c.size(); ++i) {
    c[i].alias_group = -1;
    c[i].aliases.clear();
    if ((!c[i].screened && !c[i].evaluated) || c[i].signature.size() == 0 || !(c[i].signature.norm() > 0)) continue;
    for (std::size_t g = 0; g < groups.size() && c[i].alias_group < 0; ++g)
      if (std::abs(cosine(c[i].signature, c[groups[g].front()].signature)) > alias_cos) {
        groups[g].push_back(i);
        c[i].alias_group = static_cast<int>(g);
      }
    if (c[i].alias_group < 0) {
      c[i].alias_group = static_cast<int>(groups.size());
      groups.push_back({i});
    }
  }
  for (const auto& g : groups)
    for (std::size_t i : g)
      for (std::size_t j : g)
        if (i != j) c[i].aliases.push_back(c[j].candidate.name);
  return groups;
}

Family::Family(const std::vector<Eigen::VectorXd>& signatures, const std::vector<std::vector<double>>& named_offsets,
               int draws, Family* two_sided) {
  const long k = static_cast<long>(signatures.size());
  if (k == 0) return;
  Eigen::MatrixXd c(k, k);
  for (long i = 0; i < k; ++i)
    for (long j = 0; j < k; ++j) c(i, j) = cosine(signatures[static_cast<std::size_t>(i)], signatures[static_cast<std::size_t>(j)]);
  // z = L xi with L L' = C; C is a Gram matrix (positive semi-definite up to rounding).
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(c);
  const Eigen::VectorXd root = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  const Eigen::MatrixXd l = eig.eigenvectors() * root.asDiagonal();
  const std::shared_ptr<const Eigen::MatrixXd> normals = standard_draws(k, draws);
  p_ = Eigen::MatrixXd(draws, k);
  if (two_sided) two_sided->p_ = Eigen::MatrixXd(draws, k);
  const std::vector<double> two_sided_member{kNaN};
  // Per member: its group's members (one two-sided member when no offsets are given), and whether they are all
  // two-sided (its p is then the two-sided family's).
  std::vector<const std::vector<double>*> members(static_cast<std::size_t>(k));
  std::vector<bool> only_two_sided(static_cast<std::size_t>(k));
  for (long j = 0; j < k; ++j) {
    const auto& m = named_offsets.empty() ? two_sided_member : named_offsets[static_cast<std::size_t>(j)];
    members[static_cast<std::size_t>(j)] = &m;
    only_two_sided[static_cast<std::size_t>(j)] =
        !m.empty() && std::none_of(m.begin(), m.end(), [](double delta) { return std::isfinite(delta); });
  }
  // A group's p is its smallest member p. Two-sided members: p = P(|Z| >= |z|). A named transform at delta
  // standard errors from the off value: in the quadratic approximation of its profile its statistic is
  // 2 delta z - delta^2 (chi2(1) p), positive only when the score points towards the name; taken for either
  // sign of z (conservative: the sign convention of a transform's score is not needed). A name far from
  // where noise can move the strength costs the family almost nothing.
  auto member_p = [](double z, const std::vector<double>& group) {
    double p = 1.0;
    for (double delta : group) {
      const double t = std::isfinite(delta) ? 2.0 * std::abs(delta * z) - delta * delta : z * z;
      p = std::min(p, t > 0 ? std::erfc(std::sqrt(0.5 * t)) : 1.0);
    }
    return p;
  };
  Eigen::VectorXd xi(k), z(k);
  for (int r = 0; r < draws; ++r) {
    xi = normals->col(r);
    z.noalias() = l * xi;
    for (long j = 0; j < k; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      if (two_sided) {
        two_sided->p_(r, j) = member_p(z(j), two_sided_member);
        p_(r, j) = only_two_sided[ju] ? two_sided->p_(r, j) : member_p(z(j), *members[ju]);
      } else {
        p_(r, j) = member_p(z(j), *members[ju]);
      }
    }
  }
}

double Family::tail(double p, const std::vector<long>& members) const {
  const double bonferroni = std::min(1.0, static_cast<double>(members.size()) * p);
  if (p_.rows() == 0 || members.empty()) return std::min(1.0, p);
  long count = 0;
  for (long r = 0; r < p_.rows(); ++r) {
    double m = 1.0;
    for (long j : members) m = std::min(m, p_(r, j));
    count += m <= p;
  }
  // Too few draws at or below p to estimate the tail: Bonferroni bounds it (P(min <= p) <= the sum of the members').
  if (count < kMinCount) return bonferroni;
  return std::max(std::min(1.0, p), std::min(bonferroni, static_cast<double>(count) / static_cast<double>(p_.rows())));
}

double Family::first_step(double p) const {
  std::vector<long> all(static_cast<std::size_t>(p_.cols()));
  std::iota(all.begin(), all.end(), 0L);
  if (all.empty()) return std::min(1.0, p);
  return tail(p, all);
}

std::vector<double> Family::step_down(const std::vector<double>& p) const {
  const std::size_t k = p.size();
  std::vector<std::size_t> order(k);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> adj(k, 1.0);
  double running = 0;  // adjusted p values are monotone in the order of the raw ones
  for (std::size_t s = 0; s < k; ++s) {
    std::vector<long> rest;
    for (std::size_t t = s; t < k; ++t) rest.push_back(static_cast<long>(order[t]));
    running = std::max(running, tail(p[order[s]], rest));
    adj[order[s]] = running;
  }
  return adj;
}

std::vector<double> adjust_over_groups(const Family& family, const std::vector<std::vector<std::size_t>>& groups,
                                       const std::vector<double>& p) {
  // A group's p is the smallest of its members': for exact aliases they are equal; for a transform family screened
  // at its off value the named members' statistics are bounded by the free member's likelihood ratio, so the
  // smallest is still a valid p of the group's hypothesis (no effect of that family). A member with a larger p
  // than its group's is adjusted against the whole family (never below the group's adjusted p).
  std::vector<double> gp;
  for (const auto& g : groups) {
    double m = 1.0;
    for (std::size_t i : g) m = std::min(m, p[i]);
    gp.push_back(m);
  }
  const std::vector<double> adj = family.step_down(gp);
  std::vector<double> out(p.size(), 1.0);
  for (std::size_t g = 0; g < groups.size(); ++g)
    for (std::size_t i : groups[g]) out[i] = p[i] <= gp[g] ? adj[g] : std::max(adj[g], family.first_step(p[i]));
  return out;
}

}  // namespace granum::trace::detail
