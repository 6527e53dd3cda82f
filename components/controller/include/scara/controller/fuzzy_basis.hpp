#pragma once
// The fuzzy system of eqs. 30–31: singleton fuzzifier, Gaussian input sets, product inference
// and centre-average defuzzification, written as a normalised basis:
//
//   μ_l(x_j) = exp(−½ ((x_j − c_l) / σ)²),   paper: c = (−1.25, 0, 1.25), σ = 0.6
//   γ_i(x) = Π_j μ_{l_ij}(x_j) / Σ_i Π_j μ_{l_ij}(x_j),   i = 1 … L^n  (one rule per set combination)
//   φ_k(x) = γ(x)ᵀ ϕ_k
//
// The rule index runs over the input sets lexicographically (input 0 slowest).

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace scara {

struct FuzzySetParameters {
  std::vector<double> centres{-1.25, 0.0, 1.25};
  double width = 0.6;  // σ
};

std::optional<std::string> validate(const FuzzySetParameters& sets);

class FuzzyBasis {
 public:
  FuzzyBasis(FuzzySetParameters sets, int input_count);  // throws std::invalid_argument

  int input_count() const noexcept { return input_count_; }
  int rule_count() const noexcept { return rule_count_; }

  // Writes γ(x) into `basis` (size rule_count()); allocation-free.
  void evaluate(const double* inputs, Eigen::Ref<Eigen::VectorXd> basis) noexcept;

 private:
  FuzzySetParameters sets_;
  int input_count_;
  int rule_count_;
  Eigen::VectorXd memberships_;  // L per input, input-major
};

}  // namespace scara
