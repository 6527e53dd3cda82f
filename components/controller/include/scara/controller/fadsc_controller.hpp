#pragma once
// Model-free fuzzy adaptive dynamic surface controller (eqs. 29–36):
//
//   f = −C α1 − M α̇1 − G                      (29)  the unknown model part, approximated by
//   φ_k = γ(x)ᵀ ϕ_k, k = 1 … 4                (30)–(32) one fuzzy system per joint
//   τ = −c2 S2 − S1 − ξ − φ                    (33)
//   ϕ̇_k = m γ(x) S2_k − 2 κ ϕ_k                (36)  κ is the paper's "k", the leakage
//
// The adaptive law is integrated over each control period with the update held (forward
// Euler), after τ is computed from the current weights. The fuzzy inputs x are chosen by the
// scenario from the measured and desired signals (default x = q: 3⁴ = 81 rules per joint).
//
// Tracking mode (docs/controllers.md "Tracking mode"). While its answers are not applied, eq. 36
// would integrate S2, an error FADSC does not control: the weights wind up. So the period's eq. 36
// step is undone and replaced by the conditioning step that makes the fuzzy system give the applied
// torque τ_a at the same input (a normalised projection, Hanus's conditioning on the weights):
//
//   e = τ_a − τ,   ϕ_k ← ϕ_k⁻ − γ(x) e_k / (γ(x)ᵀ γ(x)),   k = 1 … 4
//
// where ϕ⁻ are the weights before the period's eq. 36 step: then −γᵀϕ_k changes by exactly e_k, so
// τ would have been τ_a. The weights move only as far as the applied torque asks (no integration
// of S2), and a standby arrives at a switch with the weights that reproduce the torque it inherits.
// Once applied again, the adaptation gain returns as m (1 − e^{−n T/T_r}) over the n periods since
// the last conditioning, so that the weights do not lurch at the errors the previous law left.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scara/controller/fuzzy_basis.hpp"
#include "scara/controller/surface_filter.hpp"
#include "scara/controller/tracking_controller.hpp"

namespace scara {

// A signal the fuzzy system can take as an input.
struct FuzzyInput {
  enum class Signal { kPosition, kVelocity, kDesiredPosition, kDesiredVelocity, kPositionError };
  Signal signal = Signal::kPosition;
  int joint = 0;  // 0-based
};

// Parses "q1".."q4", "dq1".., "qd1".., "dqd1".., "e1".. (e = q − q_d); nullopt if unknown.
std::optional<FuzzyInput> parse_fuzzy_input(const std::string& name);
std::string fuzzy_input_name(const FuzzyInput& input);

struct FadscParameters {
  double first_surface_gain = 1.0;     // c1 > 0
  double second_surface_gain = 50.0;   // c2 > 0
  double filter_time_constant = 0.01;  // u, 0 < u < 2/3
  double adaptation_gain = 200.0;      // m > 0
  double leakage = 15.0;               // κ ≥ 0 (the paper's k in eq. 36)
  std::vector<FuzzyInput> inputs{{FuzzyInput::Signal::kPosition, 0},
                                 {FuzzyInput::Signal::kPosition, 1},
                                 {FuzzyInput::Signal::kPosition, 2},
                                 {FuzzyInput::Signal::kPosition, 3}};
  FuzzySetParameters sets;
  double tracking_time_constant = 0.5; // T_r [s]: the adaptation's return after tracking mode
};

std::optional<std::string> validate(const FadscParameters& parameters);

class FadscController final : public TrackingController {
 public:
  explicit FadscController(FadscParameters parameters);  // throws std::invalid_argument

  void configure(double control_period_s) override;
  void reset() noexcept override;
  JointVector update(double time_s, const JointState& state,
                     const JointReference& reference) noexcept override;
  void track(const JointVector& applied) noexcept override;
  std::string_view kind() const noexcept override { return "fadsc"; }
  double adaptive_weight_norm() const noexcept override;

  int rule_count() const noexcept { return basis_.rule_count(); }
  const Eigen::MatrixXd& weights() const noexcept { return weights_; }  // rules × joints

 private:
  FadscParameters parameters_;
  SurfaceFilter filter_;
  FuzzyBasis basis_;
  double period_s_ = 0.0;
  Eigen::VectorXd firing_;         // γ(x), preallocated
  Eigen::MatrixXd weights_;        // ϕ, column k = ϕ_k
  Eigen::MatrixXd weights_before_; // ϕ⁻: before the last eq. 36 step (tracking mode undoes it)
  JointVector last_torque_ = JointVector::Zero();  // the last update()'s answer
  bool releasing_ = false;         // conditioned, the adaptation gain is coming back
  double release_ = 1.0;           // m_eff / m
  double release_decay_ = 0.0;     // e^{−T/T_r}
  std::vector<double> input_values_;
};

}  // namespace scara
