#include "scara/controller/fuzzy_basis.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace scara {

std::optional<std::string> validate(const FuzzySetParameters& sets) {
  if (sets.centres.empty()) return "at least one fuzzy set centre is needed";
  for (double c : sets.centres) {
    if (!std::isfinite(c)) return "fuzzy set centres must be finite";
  }
  if (!std::isfinite(sets.width) || sets.width <= 0.0) return "fuzzy set width must be > 0";
  return std::nullopt;
}

FuzzyBasis::FuzzyBasis(FuzzySetParameters sets, int input_count)
    : sets_(std::move(sets)), input_count_(input_count), rule_count_(1) {
  if (auto error = validate(sets_)) throw std::invalid_argument("fuzzy basis: " + *error);
  if (input_count_ < 1 || input_count_ > 12) {
    throw std::invalid_argument("fuzzy basis: the number of inputs must be in [1, 12]");
  }
  for (int j = 0; j < input_count_; ++j) rule_count_ *= static_cast<int>(sets_.centres.size());
  memberships_.resize(static_cast<Eigen::Index>(sets_.centres.size()) * input_count_);
}

void FuzzyBasis::evaluate(const double* inputs, Eigen::Ref<Eigen::VectorXd> basis) noexcept {
  const int set_count = static_cast<int>(sets_.centres.size());
  const double inv_width = 1.0 / sets_.width;
  // Normalise the memberships per input. Σ_i Π_j μ = Π_j Σ_l μ_l(x_j), so this equals the
  // centre-average normalisation of eq. 30; shifting the exponents by their maximum keeps it
  // finite for inputs far outside the sets.
  for (int j = 0; j < input_count_; ++j) {
    double* mu = memberships_.data() + j * set_count;
    double largest = -INFINITY;
    for (int l = 0; l < set_count; ++l) {
      const double z = (inputs[j] - sets_.centres[l]) * inv_width;
      mu[l] = -0.5 * z * z;
      largest = std::max(largest, mu[l]);
    }
    double total = 0.0;
    for (int l = 0; l < set_count; ++l) {
      mu[l] = std::exp(mu[l] - largest);
      total += mu[l];
    }
    for (int l = 0; l < set_count; ++l) mu[l] /= total;
  }
  // Tensor product, expanded in place from the back so nothing is overwritten before use.
  basis(0) = 1.0;
  int filled = 1;
  for (int j = 0; j < input_count_; ++j) {
    const double* mu = memberships_.data() + j * set_count;
    for (int index = filled - 1; index >= 0; --index) {
      const double value = basis(index);
      for (int l = set_count - 1; l >= 0; --l) basis(index * set_count + l) = value * mu[l];
    }
    filled *= set_count;
  }
}

}  // namespace scara
