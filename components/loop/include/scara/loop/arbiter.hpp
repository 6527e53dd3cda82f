#pragma once
/// The arbiter: which controller's answer the plant applies in each period (hot swap and
/// failover, docs/deployment.md). After ros2_control's controller manager, the decision of who
/// owns the command interface is a small state machine applied at period boundaries; the
/// requests that move it (a promotion, a silence) are inputs. Pure: no clock, no DDS, no lock, no
/// allocation after construction. The plant node feeds it the answers its listener received, the
/// in-process loop the answers its controllers computed; both then apply exactly the same rules.
///
/// One period k:
///   open_period(k)    a pending promotion of id p takes effect (swap) if p answered k − 1;
///   offer(answer)*    every answer that arrived, in arrival order, screened and registered;
///   close_period()    the applied answer: the active's answer to k if it is there, else the
///                     answer to k of the first eligible standby in controller-id order
///                     (non-demoted ones first). Then failover: after F = failover_after_periods
///                     consecutive periods that the active left unanswered while a standby served,
///                     that standby becomes the active from k + 1 (F·demoted_failover_factor when
///                     the serving standby was itself demoted by an earlier failover);
///   applied(τ)        the torque the plant really applied (after the command-loss policy), for
///                     the torque step of the period's events and a swap's smoothness figures.
///
/// Bumpless swap: over B = swap_blend_periods periods from a swap at P the applied answer is
///   τ_k = w_k τ_new,k + (1 − w_k) τ_old,k,   w_k = (k − P + 1)/(B + 1),   P ≤ k < P + B,
/// where τ_old,k is the old active's answer to k, or its last answer when the one to k is missing
/// (late in realtime, a fault): a missing answer never gives the new law's raw torque. The torque
/// moves from the old law's to the new one's in B + 1 equal steps instead of one. B = 0: at once.
///
/// Fallback slew limit: a period served by a standby (the active's answer is missing) applies
///   τ_k = τ_{k−1} + clamp(τ_sb,k − τ_{k−1}, −L, L),   L_j = max(2 p99_j, max_j) of |Δτ_j|
/// over the smoothness_before_periods periods before the fallback began (the loop's own level,
/// taken once per fallback), and so does every later period until an answer of the active passes
/// unclipped: a standby whose answer is far from the applied torque (one that did not track it, or
/// a failover before it caught up) moves the arm no faster than the laws themselves did. Counted
/// in slew_limited_periods(). With tracking-mode laws (TrackingController::track) the standby's
/// answer is already within L, and the limit does not act.
/// For every swap the event carries, per joint, the step |τ(P) − τ(P − 1)|, the largest
/// |τ(k) − τ(k − 1)| for P ≤ k < P + smoothness_after_periods, and the p99 of |τ(k) − τ(k − 1)|
/// over the smoothness_before_periods periods before P (nearest rank), so that the jolt of a swap
/// is read against the loop's own chatter (docs/deployment.md "Bumpless swap").
///
/// Bumpless figures of every swap and failover, per joint (docs/deployment.md "Bumpless under real
/// timing"): with S the switch (a swap's P; a failover's first standby-served period), the laws'
/// own level is max(2 p99, max) of |Δτ| over the 1000 periods before S and, separately, over the
/// 1000 periods from S + 600 (kSettledFrom, kSettledPeriods); the event carries both windows' p99
/// and max and the largest |Δτ| over [S, S + 500) (kAfterSwitchPeriods). The report divides the
/// latter by the level. A window cut short by the end of the run says how many periods it had.
///
/// Rejections (each counted): an id not in the accepted list (unknown), a non-finite torque, a
/// finite one with some |τ_j| > torque_bound (out of range), an answer to a period other than the
/// open one or a second answer to it (stale), the active's first answer to a period already
/// closed (late; the active of that period, not of the arrival). A standby is eligible once it
/// has given standby_eligible_after accepted answers (its filters have settled); one demoted by a
/// failover must give that many more first, so a stalled controller that resumes does not take
/// control straight back.

#include <array>
#include <cstdint>
#include <vector>

#include "scara/common/types.hpp"

namespace scara::loop {

inline constexpr int kMaxControllers = 8;
inline constexpr int kMaxEvents = 64;

struct ArbiterParameters {
  std::vector<std::int32_t> controller_ids;   ///< accepted ids, in standby priority order (≤ kMaxControllers)
  std::int32_t initial_active = -1;           ///< −1: the first accepted id
  std::uint64_t failover_after_periods = 5;   ///< F ≥ 1
  std::uint64_t standby_eligible_after = 200; ///< answers before a standby may serve
  double torque_bound = 1.0e4;                ///< |τ_j| above this is out of range
  std::uint64_t demoted_failover_factor = 20;
  std::int64_t swap_window_periods = 10;      ///< a swap's missed_periods counts misses in [period, period + this)
  std::int64_t swap_blend_periods = 0;        ///< B: periods over which a swap blends old → new (0: at once)
  std::int64_t smoothness_before_periods = 1000;  ///< a swap's p99 |Δτ| is taken over this many periods before it (≤ kTorqueHistory)
  std::int64_t smoothness_after_periods = 100;    ///< a swap's largest |Δτ| is taken over this many periods from it
};

inline constexpr int kTorqueHistory = 1024;  ///< |Δτ| periods the arbiter keeps for a swap's p99
inline constexpr std::int64_t kAfterSwitchPeriods = 500;  ///< bumpless: the largest |Δτ| over [S, S + this)
inline constexpr std::int64_t kSettledFrom = 600;         ///< bumpless: the new law's own level from S + this …
inline constexpr std::int64_t kSettledPeriods = 1000;     ///< … over this many periods
inline constexpr int kMaxOpenWindows = 8;                 ///< switches measured at once (more: not measured)

/// Throws std::invalid_argument naming the parameter and the rule.
void validate(const ArbiterParameters& parameters);

enum class Verdict : std::int32_t {
  kAccepted = 0,
  kUnknownController,
  kNonFinite,
  kOutOfRange,
  kStale,
  kLate,
};

/// One controller's answer to one state.
struct Answer {
  std::int32_t controller_id = -1;
  std::uint64_t state_seq = 0;             ///< the period it answers
  JointVector torque = JointVector::Zero();
  std::int64_t received_ns = 0;            ///< when it arrived (the caller's clock; 0 in-process)
  double adaptive_weight_norm = 0.0;       ///< the controller's diagnostics, carried along; no rule reads it
  std::int64_t compute_time_ns = -1;       ///< its update() time (< 0: not measured); no rule reads it
};

/// The rules that need no loop state (unknown id, non-finite, out of range); safe to call from
/// any thread. kAccepted means "not rejected by these rules".
Verdict screen(const ArbiterParameters& parameters, const Answer& answer) noexcept;

enum class EventKind : std::int32_t { kSwap = 1, kFailover = 2 };
/// "swap" or "failover", as the reports spell it.
constexpr const char* to_string(EventKind kind) noexcept { return kind == EventKind::kSwap ? "swap" : "failover"; }

/// One change of the active controller.
struct ArbitrationEvent {
  EventKind kind = EventKind::kSwap;
  std::int64_t period = 0;                ///< the first period with `to` as the active
  std::int32_t from = -1, to = -1;
  double torque_step = 0.0;               ///< max_j |τ_applied(period) − τ_applied(period − 1)| (failover: at its last standby-served period)
  std::int64_t last_from_period = -1;     ///< the last period applied from `from`
  std::int64_t first_served_period = -1;  ///< failover: the first period a standby served
  std::uint64_t missed_periods = 0;       ///< swap: misses in the window; failover: misses since last_from_period
  std::int64_t takeover_ns = -1;          ///< failover: state of the first period of the active's silence sent → the standby's answer received
  // Swap only (zero for a failover): the smoothness figures, per joint.
  std::int64_t blend_periods = 0;                    ///< B applied to this swap
  JointVector step = JointVector::Zero();            ///< |τ(period) − τ(period − 1)|
  JointVector max_change_after = JointVector::Zero();   ///< max |Δτ| over [period, period + smoothness_after_periods)
  JointVector p99_change_before = JointVector::Zero();  ///< p99 |Δτ| over the smoothness_before_periods before period
  std::int64_t before_samples = 0;                   ///< how many periods that p99 had (fewer early in a run)
  // Swap and failover: the bumpless figures (see the class comment), per joint.
  std::int64_t switch_period = -1;                   ///< S; −1: not measured (too many switches at once)
  JointVector level_p99_before = JointVector::Zero();   ///< p99 |Δτ| over the 1000 periods before S
  JointVector level_max_before = JointVector::Zero();   ///< max |Δτ| over the same periods
  std::int64_t level_before_samples = 0;
  JointVector max_change_after_switch = JointVector::Zero();  ///< max |Δτ| over [S, S + 500)
  std::int64_t after_switch_samples = 0;
  JointVector level_p99_settled = JointVector::Zero();  ///< p99 |Δτ| over [S + 600, S + 1600)
  JointVector level_max_settled = JointVector::Zero();  ///< max |Δτ| over the same periods
  std::int64_t level_settled_samples = 0;
};

struct RejectionCounts {
  std::uint64_t unknown_controller = 0, non_finite = 0, out_of_range = 0, stale = 0, late = 0;
};

/// The decision of one period.
struct PeriodDecision {
  std::int64_t period = -1;
  std::int32_t controller_id = -1;  ///< whose answer is applied; −1: none
  bool from_standby = false;
  JointVector torque = JointVector::Zero();  ///< that answer (zero when none)
  std::int64_t received_ns = -1;
  double adaptive_weight_norm = 0.0;  ///< that answer's (0 when none)
  double blend_weight = 1.0;          ///< w of a bumpless swap's blend (1: the answer alone)
  bool slew_limited = false;          ///< the fallback slew limit clipped this period's torque

  /// No answer applied: the period is a deadline miss (the arbiter counts it in misses()).
  constexpr bool missed() const noexcept { return controller_id < 0; }
};

class Arbiter {
 public:
  explicit Arbiter(ArbiterParameters parameters);  ///< throws std::invalid_argument
  void reset() noexcept;

  /// Period k opens; its state was sent at `state_send_ns`. Returns true if a swap took effect.
  bool open_period(std::int64_t period, std::int64_t state_send_ns) noexcept;
  /// An answer that arrived (before or after close_period of the open period).
  Verdict offer(const Answer& answer) noexcept;
  /// A promotion request for `controller_id`; an id that is not accepted is ignored. Counted.
  void request_promotion(std::int32_t controller_id) noexcept;
  /// Closes the open period and decides.
  PeriodDecision close_period() noexcept;
  /// The torque the plant applied in the period just closed (after the command-loss policy).
  void applied(const JointVector& torque) noexcept;
  /// Ends the run: a swap event still in its window is recorded.
  void finish() noexcept;

  // Queries (the lockstep plant waits on these; tests read them).
  std::int32_t active() const noexcept { return active_; }
  std::int64_t open() const noexcept { return open_; }
  bool closed() const noexcept { return closed_; }
  /// Has `controller_id` an accepted answer to the open period?
  bool answered(std::int32_t controller_id) const noexcept;
  bool eligible(std::int32_t controller_id) const noexcept;
  bool registered(std::int32_t controller_id) const noexcept;
  /// Demoted by a failover and not asked for since (it serves after the others).
  bool demoted(std::int32_t controller_id) const noexcept;
  std::uint64_t answers(std::int32_t controller_id) const noexcept;
  bool accepts(std::int32_t controller_id) const noexcept { return index_of(controller_id) >= 0; }
  std::int32_t pending_promotion() const noexcept { return requested_; }

  const ArbiterParameters& parameters() const noexcept { return parameters_; }
  const RejectionCounts& rejections() const noexcept { return rejected_; }
  std::uint64_t misses() const noexcept { return misses_; }  ///< periods closed with no answer applied
  std::uint64_t max_consecutive_misses() const noexcept { return max_consecutive_; }
  std::int64_t last_miss_period() const noexcept { return last_miss_period_; }
  std::int64_t longest_gap_end() const noexcept { return longest_gap_end_; }
  std::uint64_t served_by_standby() const noexcept { return served_by_standby_; }
  std::uint64_t promotion_requests() const noexcept { return promotion_requests_; }
  std::uint64_t slew_limited_periods() const noexcept { return slew_limited_periods_; }
  int event_count() const noexcept { return event_count_; }
  const ArbitrationEvent& event(int i) const noexcept { return events_[static_cast<std::size_t>(i)]; }

 private:
  struct Slot {
    bool registered = false;
    std::uint64_t answers = 0;       // accepted answers so far
    std::uint64_t eligible_at = 0;   // after a demotion: answers needed before serving again
    bool demoted = false;
    std::int64_t answered_period = -1;  // the newest period it answered
    JointVector torque = JointVector::Zero();
    std::int64_t received_ns = 0;
    double adaptive_weight_norm = 0.0;
  };

  int index_of(std::int32_t controller_id) const noexcept;
  bool eligible_index(int index) const noexcept;
  int record(const ArbitrationEvent& event) noexcept;  // its index, −1 when the array is full
  void record_swap() noexcept;
  void count_miss() noexcept;                           // close_period: no answer applied
  void fail_over(int active_index, int applied) noexcept;  // close_period: the standby in slot `applied` takes over
  void measure_swap_start(const JointVector& step) noexcept;
  /// Nearest-rank p99 and the max of the newest `n` |Δτ| in the ring (n ≤ kTorqueHistory).
  void recent_level(std::int64_t n, JointVector& p99, JointVector& max) noexcept;
  void open_window(std::int64_t start) noexcept;        // a switch at `start` (its |Δτ| not yet in the ring)
  void attach_window(std::int64_t start, int event) noexcept;
  void drop_window(std::int64_t start) noexcept;
  void advance_windows(std::int64_t period, const JointVector& change) noexcept;
  void close_window(int w, std::int64_t settled_samples) noexcept;
  JointVector slew_limited(const JointVector& torque, bool& clipped) noexcept;
  int serving_index(int active_index) const noexcept;
  bool was_active(std::int32_t controller_id, std::int64_t period) const noexcept;  // the active of that period
  static constexpr std::int64_t kActiveHistory = 16;  // periods whose active the arbiter remembers  // whose answer to the open period applies; −1: none
  void shape_torque(const JointVector& answer, PeriodDecision& decision) noexcept;  // blend or slew limit

  struct Window {  // one switch's bumpless figures being measured
    bool open = false;
    int event = -1;                 // index in events_ once recorded
    std::int64_t start = 0;
    ArbitrationEvent figures;       // the bumpless fields only
  };

  ArbiterParameters parameters_;
  std::array<Slot, kMaxControllers> slots_{};
  std::array<ArbitrationEvent, kMaxEvents> events_{};
  int event_count_ = 0;
  RejectionCounts rejected_;

  std::int32_t active_ = -1;
  std::int32_t requested_ = -1;
  std::int64_t open_ = -1;
  bool closed_ = true;
  bool swapped_now_ = false;
  bool swap_pending_ = false;
  ArbitrationEvent swap_event_;
  bool failover_now_ = false;
  ArbitrationEvent failover_event_;
  JointVector last_applied_ = JointVector::Zero();
  int blend_from_ = -1;                  // the old active's slot while a swap blends
  std::array<JointVector, kTorqueHistory> changes_{};  // |Δτ| of the last periods, a ring
  std::int64_t change_count_ = 0;        // |Δτ| recorded so far (the ring holds the newest kTorqueHistory)
  std::array<double, kTorqueHistory> scratch_{};       // for the p99, without allocating

  std::uint64_t active_silent_ = 0;       // consecutive periods without the active's answer
  std::int64_t open_send_ns_ = 0;         // when the open period's state was sent
  std::int64_t silence_send_ns_ = 0;      // when the state of the first period of that silence was sent
  std::int64_t last_active_period_ = -1;  // the last period applied from the active
  std::int64_t first_served_ = -1;        // first standby-served period of the current silence
  std::int64_t first_served_ns_ = -1;
  std::uint64_t silent_misses_ = 0;

  std::uint64_t misses_ = 0, consecutive_ = 0, max_consecutive_ = 0;
  std::int64_t last_miss_period_ = -1, longest_gap_end_ = -1;
  std::uint64_t served_by_standby_ = 0, promotion_requests_ = 0;

  std::array<Window, kMaxOpenWindows> windows_{};
  std::array<std::int32_t, kActiveHistory> active_of_period_{};  // the active of period k at [k % 16]
  bool fallback_started_now_ = false;   // this period is the first standby-served one of a silence
  std::int64_t fallback_window_ = -1;   // start of the open window of the current fallback (−1: none)
  bool slewing_ = false;                // the fallback slew limit is engaged
  JointVector slew_limit_ = JointVector::Zero();
  std::uint64_t slew_limited_periods_ = 0;
};

}  // namespace scara::loop
