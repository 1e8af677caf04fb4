// Model term lists: keywords, explicit term lists and their Design-Expert style names.
#include "granum/study/model_terms.hpp"

#include <algorithm>
#include <cctype>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

namespace granum::study {

int Term::degree() const { return std::accumulate(powers.begin(), powers.end(), 0); }
int Term::max_power() const { return powers.empty() ? 0 : *std::max_element(powers.begin(), powers.end()); }

bool term_order_less(const Term& a, const Term& b) {
  if (a.degree() != b.degree()) return a.degree() < b.degree();
  if (a.max_power() != b.max_power()) return a.max_power() < b.max_power();
  return a.powers > b.powers;  // lexicographically descending: A before B, A2B before AB2
}

std::string term_name(const Term& t, const std::vector<std::string>& factors) {
  if (t.is_intercept()) return "Intercept";
  const bool short_names = std::all_of(factors.begin(), factors.end(), [](const auto& f) { return f.size() == 1; });
  std::string s;
  for (std::size_t j = 0; j < t.powers.size(); ++j) {
    const int p = t.powers[j];
    if (p == 0) continue;
    if (short_names) {
      s += factors[j];
      if (p > 1) s += std::to_string(p);
    } else {
      if (!s.empty()) s += '*';
      s += factors[j];
      if (p > 1) {
        s += '^';
        s += std::to_string(p);
      }
    }
  }
  return s;
}

namespace {
void monomials(int k, int j, int left, std::vector<int>& cur, int max_power, std::vector<Term>& out) {
  if (j == k) {
    if (left == 0) out.push_back(Term{cur});
    return;
  }
  for (int p = std::min(left, max_power); p >= 0; --p) {
    cur[j] = p;
    monomials(k, j + 1, left - p, cur, max_power, out);
  }
  cur[j] = 0;
}
}  // namespace

std::vector<Term> polynomial_terms(int k, int max_degree, int max_power) {
  std::vector<Term> out;
  std::vector<int> cur(k, 0);
  for (int d = 1; d <= max_degree; ++d) monomials(k, 0, d, cur, max_power, out);
  std::stable_sort(out.begin(), out.end(), term_order_less);
  return out;
}

Term parse_term(std::string_view text, const std::vector<std::string>& factors) {
  const std::size_t k = factors.size();
  Term t{std::vector<int>(k, 0)};
  std::string s(text);
  if (s == "Intercept" || s == "intercept" || s == "1") return t;
  // Longest factor names first so that a name that is a prefix of another does not steal its characters.
  std::vector<std::size_t> idx(k);
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](auto a, auto b) { return factors[a].size() > factors[b].size(); });
  std::size_t i = 0;
  while (i < s.size()) {
    if (s[i] == '*' || s[i] == '.') { ++i; continue; }
    bool matched = false;
    for (std::size_t j : idx) {
      const auto& f = factors[j];
      if (!f.empty() && s.compare(i, f.size(), f) == 0) {
        i += f.size();
        int p = 1;
        if (i < s.size() && s[i] == '^') ++i;
        if (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) {
          p = 0;
          while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) p = 10 * p + (s[i++] - '0');
        }
        if (p < 1 || p > 9) throw std::invalid_argument(fmt::format("term '{}': power out of range", text));
        t.powers[j] += p;
        matched = true;
        break;
      }
    }
    if (!matched) {
      std::string names;
      for (const auto& f : factors) { if (!names.empty()) names += ", "; names += f; }
      throw std::invalid_argument(
          fmt::format("term '{}': '{}' is not a factor (factors: {})", text, s.substr(i), names));
    }
  }
  if (t.is_intercept()) throw std::invalid_argument(fmt::format("term '{}' is empty", text));
  return t;
}

std::vector<Term> parse_model(std::string_view spec, const std::vector<std::string>& factors) {
  const int k = static_cast<int>(factors.size());
  std::vector<Term> out{Term{std::vector<int>(k, 0)}};
  auto add = [&](const Term& t) {
    if (std::find(out.begin(), out.end(), t) == out.end()) out.push_back(t);
  };
  auto remove = [&](const Term& t) {
    if (t.is_intercept()) throw std::invalid_argument("the intercept cannot be removed");
    out.erase(std::remove(out.begin(), out.end(), t), out.end());
  };
  auto keyword = [&](std::string w, std::vector<Term>& terms) {
    std::transform(w.begin(), w.end(), w.begin(), [](unsigned char c) { return std::tolower(c); });
    if (w == "linear" || w == "mean") terms = w == "mean" ? std::vector<Term>{} : polynomial_terms(k, 1, 1);
    else if (w == "2fi" || w == "interaction") terms = polynomial_terms(k, 2, 1);
    else if (w == "quadratic") terms = polynomial_terms(k, 2, 2);
    else if (w == "cubic") terms = polynomial_terms(k, 3, 3);
    else if (w == "quartic") terms = polynomial_terms(k, 4, 4);
    else return false;
    return true;
  };
  std::string tok;
  std::vector<std::string> tokens;
  for (char c : spec) {
    if (c == ' ' || c == ',' || c == '\t' || c == '+') {
      if (!tok.empty()) tokens.push_back(tok);
      tok.clear();
    } else {
      tok += c;
    }
  }
  if (!tok.empty()) tokens.push_back(tok);
  if (tokens.empty()) throw std::invalid_argument("empty model specification");
  for (const auto& raw : tokens) {
    const bool minus = raw[0] == '-';
    const std::string body = minus ? raw.substr(1) : raw;
    if (body.empty()) throw std::invalid_argument("'-' without a term in the model specification");
    std::vector<Term> terms;
    if (!keyword(body, terms)) terms = {parse_term(body, factors)};
    for (const auto& t : terms) {
      if (minus) remove(t);
      else add(t);
    }
  }
  return out;
}

bool is_hierarchical(const std::vector<Term>& terms) {
  for (const auto& t : terms) {
    for (std::size_t j = 0; j < t.powers.size(); ++j) {
      if (t.powers[j] == 0) continue;
      Term parent = t;
      --parent.powers[j];
      if (std::find(terms.begin(), terms.end(), parent) == terms.end()) return false;
    }
  }
  return true;
}

}  // namespace granum::study
