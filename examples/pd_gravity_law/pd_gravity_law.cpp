// pd_gravity: joint-space PD plus gravity compensation on the nominal model (Takegaki & Arimoto,
// 1981), the simplest model-based law beside the paper's DSC (eq. 23) and FADSC (eqs. 29-36):
//
//   tau = K_p (q_d - q) + K_d (qdot_d - qdot) + G_hat(q) + b
//
// G_hat is eq. 10's gravity vector on the nominal model (Table 1: for this SCARA only joint 3, the
// vertical shaft, carries gravity: G = [0, 0, -(m3 + m4) g, 0]). The law has no internal state, so
// its tracking mode (bumpless transfer) is the bias b of scara/controller/tracking_bias.hpp, as for
// CTC: while it is a standby b takes up the difference to the applied torque, once active b fades
// with the time constant T_b.
#include <stdexcept>
#include <string>

#include <scara/controller/law_plugin.hpp>
#include <scara/controller/tracking_bias.hpp>
#include <scara/model/scara_model.hpp>

namespace {

using scara::JointVector;
using scara::LawParameters;

class PdGravityLaw final : public scara::TrackingController {
 public:
  // Every key is optional. The defaults are bounded by the sampled loop, not by the joints' own
  // inertia: joints 1 and 2 are coupled (M12 ~ 0.9 kg m^2 at q2 = 0), so with the other joint free
  // each sees only M11 - M12^2/M22 ~ 0.21 and M22 - M12^2/M11 ~ 0.05 kg m^2, and K_d T / M_eff must
  // stay well below 2 at T = 1 ms. Joint 4 has 100 N m of static friction to break away from; its
  // inertia is 0.051 kg m^2 in the default scenario (a 0.05 drive inertia, docs/scenarios.md) and
  // 0.00135 in the literal `paper` one, where K_d,4 T / M44 = 1.1 is still inside the sampled limit.
  explicit PdGravityLaw(const LawParameters& p) {
    p.expect_keys({"kp", "kd", "shaft_and_tool_mass", "tracking_time_constant"});
    kp_ = p.has("kp") ? p.joints("kp", LawParameters::positive, "must be finite and > 0 [N m/rad or N/m]")
                      : JointVector(2000.0, 500.0, 6000.0, 2000.0);
    kd_ = p.has("kd") ? p.joints("kd", LawParameters::positive, "must be finite and > 0 [N m s/rad or N s/m]")
                      : JointVector(100.0, 20.0, 400.0, 1.5);
    model_.link3_mass = 0.5 * p.number_or("shaft_and_tool_mass", 6.0, LawParameters::positive,
                                          "must be finite and > 0 [kg] (m3 + m4 of the nominal model)");
    model_.link4_mass = model_.link3_mass;
    tracking_time_constant_ = p.number_or("tracking_time_constant", 0.2, LawParameters::positive,
                                          "must be finite and > 0 [s]");
    gravity_ = scara::gravity_vector(model_);
  }

  void configure(double control_period_s) override {
    if (!(control_period_s > 0.0)) throw std::invalid_argument("pd_gravity: the control period must be > 0");
    bias_.configure(control_period_s, tracking_time_constant_);
    bias_.reset();
  }
  void reset() noexcept override { bias_.reset(); }
  JointVector update(double, const scara::JointState& state, const scara::JointReference& reference) noexcept override {
    return bias_.output(kp_.cwiseProduct(reference.position - state.position) +
                        kd_.cwiseProduct(reference.velocity - state.velocity) + gravity_);
  }
  void track(const JointVector& applied) noexcept override { bias_.condition(applied); }
  std::string_view kind() const noexcept override { return "pd_gravity"; }

 private:
  JointVector kp_, kd_, gravity_;
  scara::ScaraParameters model_;
  double tracking_time_constant_ = 0.2;
  scara::TrackingBias bias_;
};

}  // namespace

SCARA_CONTROL_LAW_PLUGIN(PdGravityLaw, "pd_gravity", "PD plus gravity compensation on the nominal model (example plugin)")
