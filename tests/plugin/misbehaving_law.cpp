// misbehaving: PD plus gravity compensation that misbehaves on purpose, for the tests of
// "a bad plugin never crashes the plant" (docs/control-laws.md "A bad plugin"). Keys, all optional:
//   throw_in_configure: 1      configure() throws
//   nan_from_s: T              from sim time T on, every answer is NaN
//   absurd_from_s: T           from sim time T on, every answer is 1e9 on every joint
//   block_from_s: T            from sim time T on, every update() sleeps block_ms
//   block_ms: D                (default 50)
#include <chrono>
#include <limits>
#include <stdexcept>
#include <thread>

#include <scara/controller/law_plugin.hpp>
#include <scara/model/scara_model.hpp>

namespace {

using scara::JointVector;
using scara::LawParameters;

class MisbehavingLaw final : public scara::TrackingController {
 public:
  explicit MisbehavingLaw(const LawParameters& p) {
    p.expect_keys({"throw_in_configure", "nan_from_s", "absurd_from_s", "block_from_s", "block_ms"});
    throw_in_configure_ = p.number_or("throw_in_configure", 0.0, LawParameters::non_negative, "must be 0 or 1") != 0.0;
    nan_from_s_ = p.number_or("nan_from_s", kNever, LawParameters::non_negative, "must be >= 0 [s]");
    absurd_from_s_ = p.number_or("absurd_from_s", kNever, LawParameters::non_negative, "must be >= 0 [s]");
    block_from_s_ = p.number_or("block_from_s", kNever, LawParameters::non_negative, "must be >= 0 [s]");
    block_ms_ = p.number_or("block_ms", 50.0, LawParameters::positive, "must be > 0 [ms]");
    gravity_ = scara::gravity_vector(scara::ScaraParameters{});
  }
  void configure(double) override {
    if (throw_in_configure_) throw std::runtime_error("misbehaving: configure throws as its scenario asked");
  }
  void reset() noexcept override {}
  JointVector update(double time_s, const scara::JointState& state, const scara::JointReference& reference) noexcept override {
    if (time_s >= block_from_s_) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(block_ms_));
    if (time_s >= nan_from_s_) return JointVector::Constant(std::numeric_limits<double>::quiet_NaN());
    if (time_s >= absurd_from_s_) return JointVector::Constant(1e9);
    return JointVector(2000.0, 500.0, 6000.0, 2000.0).cwiseProduct(reference.position - state.position) +
           JointVector(100.0, 20.0, 400.0, 1.5).cwiseProduct(reference.velocity - state.velocity) + gravity_;
  }
  void track(const JointVector&) noexcept override {}
  std::string_view kind() const noexcept override { return "misbehaving"; }

 private:
  static constexpr double kNever = std::numeric_limits<double>::infinity();
  bool throw_in_configure_ = false;
  double nan_from_s_ = kNever, absurd_from_s_ = kNever, block_from_s_ = kNever, block_ms_ = 50.0;
  JointVector gravity_;
};

}  // namespace

SCARA_CONTROL_LAW_PLUGIN(MisbehavingLaw, "misbehaving", "a law that misbehaves on purpose (tests)")
