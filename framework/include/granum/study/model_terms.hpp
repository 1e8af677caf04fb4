#pragma once
// Polynomial model terms of a response surface. A term is a monomial of the (coded) factors, stored as one power
// per factor. Names follow Design-Expert: Intercept, A, B, AB, A2 (= A^2), A2B (= A^2 B), ABC, ... where the
// letters are the factor names given by the user (factors D,E give D, E, DE, D2, E2).
#include <string>
#include <string_view>
#include <vector>

namespace granum::study {

struct Term {
  std::vector<int> powers;  // one exponent per factor; all zero = intercept
  int degree() const;
  int max_power() const;
  bool is_intercept() const { return degree() == 0; }
  bool operator==(const Term& o) const { return powers == o.powers; }
};

// Design-Expert's display order: by degree, then pure interactions before higher powers (AB before A2,
// ABC before A2B before A3), then A before B.
bool term_order_less(const Term& a, const Term& b);

// "A2B" for single-letter factor names; "x1^2*x2" when a factor name has more than one character.
std::string term_name(const Term& t, const std::vector<std::string>& factors);

// All monomials of total degree in [1, max_degree] (with max single power `max_power`), in display order.
std::vector<Term> polynomial_terms(int k, int max_degree, int max_power);

// Parses a model: a keyword (linear, 2fi, quadratic, cubic), an explicit list of terms separated by blanks or
// commas ("A B AB A2 B2 A3", "A^2", "A*B" also accepted), or a mix; a term or keyword prefixed by '-' is removed
// ("quadratic -E2"). The intercept is always first. Throws std::invalid_argument naming the bad token.
std::vector<Term> parse_model(std::string_view spec, const std::vector<std::string>& factors);
Term parse_term(std::string_view text, const std::vector<std::string>& factors);

// True when every term's "parents" (the term with one power lowered) are in the model; Design-Expert warns when
// a reduced model is not hierarchical because the actual-units equation then changes meaning.
bool is_hierarchical(const std::vector<Term>& terms);

}  // namespace granum::study
