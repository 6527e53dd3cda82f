#include "plant_node.hpp"

#include <algorithm>
#include <cmath>

#include "conversions.hpp"
#include "scara/dds/run_figures_msg.hpp"
#include "scara/common/nearest_rank.hpp"
#include "scara/dds/clock.hpp"
#include "scara/dds/signals.hpp"
#include "scara/loop/release_schedule.hpp"
#include "scara/scenario/factory.hpp"
#include "scara_msgsPubSubTypes.h"

namespace scara::plant_node {

using namespace eprosima::fastdds::dds;

LatencySummary summarize_latency(std::vector<std::int64_t>& samples) {
  LatencySummary summary;
  if (samples.empty()) return summary;
  std::sort(samples.begin(), samples.end());
  const auto rank = [&](double q) { return samples[nearest_rank(q, samples.size()) - 1]; };
  summary.samples = samples.size();
  summary.p50_ns = rank(0.50);
  summary.p90_ns = rank(0.90);
  summary.p99_ns = rank(0.99);
  summary.p999_ns = rank(0.999);
  summary.max_ns = samples.back();
  return summary;
}

namespace {

// The options with every default resolved from the config and the scenario.
Options resolved(Options options, const dds::DdsConfig& config, const Scenario& scenario) {
  if (options.duration_s <= 0.0) throw std::invalid_argument("--duration: must be > 0");
  if (!(options.deadline_fraction > 0.0 && options.deadline_fraction < 1.0)) {
    throw std::invalid_argument("--deadline-fraction: must be in (0, 1)");
  }
  if (!(options.wake_early_s >= 0.0 && options.wake_early_s < 0.5 * scenario.control_period_s)) {
    throw std::invalid_argument("--wake-early-us: must be in [0, half the control period)");
  }
  if (options.accepted_controller_ids.empty()) options.accepted_controller_ids = config.accepted_controller_ids;
  if (options.initial_active_id < 0) options.initial_active_id = options.accepted_controller_ids.front();
  if (options.launched_controller_ids.empty()) options.launched_controller_ids = {options.initial_active_id};
  options.faults.check_controllers(options.accepted_controller_ids);
  options.scheduled_swaps.clear();
  for (const std::string& spec : options.scheduled_swap_specs) {
    options.scheduled_swaps.push_back(loop::parse_scheduled_swap(spec, scenario.control_period_s));
  }
  loop::check_scheduled_swaps(options.scheduled_swaps, options.initial_active_id);
  return options;
}

loop::PeriodParameters period_parameters(const Options& options, const Scenario& scenario) {
  loop::PeriodParameters p{make_arbiter_parameters(scenario, options.accepted_controller_ids, options.initial_active_id),
                           scenario.loop.command_loss, options.faults, {}, scenario.control_period_s};
  // As the in-process loop's promote_at: asked before the period J + S opens.
  for (const loop::ScheduledSwap& swap : options.scheduled_swaps) p.promotions.push_back({swap.promote_period, swap.controller_id});
  return p;
}

}  // namespace

PlantNode::PlantNode(const Scenario& scenario, const dds::DdsConfig& config, Options options)
    : NodeBase(scenario, config, resolved(std::move(options), config, scenario)),
      plant_(scenario.plant),
      core_(plant_, period_parameters(options_, scenario_)),
      lockstep_wait_(core_.arbiter().parameters(), options_.launched_controller_ids),
      periods_(loop::period_count(options_.duration_s, scenario_.control_period_s)),
      realtime_(options_.clock == ClockMode::kRealtime) {
  latency_ns_.assign(static_cast<std::size_t>(periods_), -1);
  compute_times_ = loop::ComputeTimes(core_.arbiter().parameters().controller_ids);
  for (auto& period : non_finite_period_) period.store(-1, std::memory_order_relaxed);
  command_writers_ = loop::CommandWriters(core_.arbiter().parameters().controller_ids);  // before any listener
  for (const loop::ScheduledSwap& swap : options_.scheduled_swaps) lockstep_wait_.join(swap.controller_id, swap.join_period);

  listener_ = std::make_unique<dds::TakeListener<msg::TorqueCommand, PlantNode>>(*this);
  monitor_listener_ = std::make_unique<dds::TakeListener<msg::MonitorStatus, PlantNode>>(*this);
  promotion_listener_ = std::make_unique<dds::TakeListener<msg::PromotionRequest, PlantNode>>(*this);
  participant_ = std::make_unique<dds::Participant>(config_, options_.domain, "scara_plant");
  dds::Participant& p = *participant_;
  command_reader_ = p.reader(p.topic(config_.command, TypeSupport(new msg::TorqueCommandPubSubType())),
                             config_.command.reader_profile_for(realtime_), listener_.get());
  monitor_reader_ = p.reader(p.topic(config_.monitor_status, TypeSupport(new msg::MonitorStatusPubSubType())),
                             config_.monitor_status.reader_profile, monitor_listener_.get());
  state_writer_ = p.writer(p.topic(config_.state, TypeSupport(new msg::JointStatePubSubType())),
                           config_.state.writer_profile);
  observed_state_writer_ = p.writer(p.topic(config_.observed_state, TypeSupport(new msg::JointStatePubSubType())),
                                    config_.observed_state.writer_profile);
  decision_writer_ = p.writer(p.topic(config_.decision, TypeSupport(new msg::LoopDecisionPubSubType())),
                              config_.decision.writer_profile);
  metrics_writer_ = p.writer(p.topic(config_.metrics, TypeSupport(new msg::MetricsPubSubType())),
                             config_.metrics.writer_profile);
  promotion_reader_ = p.reader(p.topic(config_.promotion, TypeSupport(new msg::PromotionRequestPubSubType())),
                               config_.promotion.reader_profile, promotion_listener_.get());
  arbitration_writer_ = p.writer(p.topic(config_.arbitration, TypeSupport(new msg::ArbitrationStatusPubSubType())),
                                 config_.arbitration.writer_profile);
  live_active_.store(core_.arbiter().active());
}

PlantNode::~PlantNode() {
  // Delete the DDS entities first: no listener call may run once members start going away.
  participant_.reset();
}

// The monitor's status: its first says its readers matched; its rows pace lockstep (listener thread).
void PlantNode::on_sample(const msg::MonitorStatus& status) noexcept {
  monitor_ready_.store(true, std::memory_order_release);
  monitor_rows_.store(status.rows_recorded(), std::memory_order_release);
  monitor_wake_.fetch_add(1, std::memory_order_release);
  dds::futex_wake_all(monitor_wake_);
}

// An operator's or a settled standby's PromotionRequest (listener thread); the id list is read-only.
void PlantNode::on_sample(const msg::PromotionRequest& request) noexcept {
  promotion_requests_.fetch_add(1, std::memory_order_relaxed);
  if (core_.arbiter().accepts(request.controller_id())) {
    requested_active_.store(request.controller_id(), std::memory_order_release);
  }
}

// Listener thread. Fast DDS calls one reader's listener from one thread at a time, so the ring has
// a single producer. The rules that need no loop state are applied here (a flood of unknown ids
// or NaNs never reaches the loop); the arbiter applies the rest when the loop drains the ring.
void PlantNode::on_sample(const msg::TorqueCommand& command,
                          const eprosima::fastrtps::rtps::InstanceHandle_t& writer) noexcept {
  if (!realtime_) note_writer(static_cast<std::int32_t>(command.controller_id()), writer);
  const loop::Answer answer{static_cast<std::int32_t>(command.controller_id()), command.state_seq(),
                            torque_of(command), dds::monotonic_ns(), command.adaptive_weight_norm(),
                            command.compute_time_ns()};
  const loop::Verdict verdict = loop::screen(core_.arbiter().parameters(), answer);
  if (verdict == loop::Verdict::kUnknownController) {
    rejected_unknown_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (verdict == loop::Verdict::kOutOfRange) {
    rejected_out_of_range_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (verdict == loop::Verdict::kNonFinite) {
    rejected_non_finite_.fetch_add(1, std::memory_order_relaxed);
    // A nan period of the fault schedule waits for it in lockstep (an accepted id: screened after the id).
    const auto& ids = core_.arbiter().parameters().controller_ids;
    const auto period = static_cast<std::int64_t>(answer.state_seq);
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (ids[i] == answer.controller_id && period > non_finite_period_[i].load(std::memory_order_relaxed)) {
        non_finite_period_[i].store(period, std::memory_order_release);
      }
    }
    wake_.fetch_add(1, std::memory_order_release);
    dds::futex_wake_all(wake_);
    return;
  }
  const std::uint64_t head = ring_head_.load(std::memory_order_relaxed);
  if (head - ring_tail_.load(std::memory_order_acquire) >= kRing) {
    ring_overflows_.fetch_add(1, std::memory_order_relaxed);  // the loop is not draining: counted as stale
    return;
  }
  ring_[head % kRing] = answer;
  ring_head_.store(head + 1, std::memory_order_release);
  wake_.fetch_add(1, std::memory_order_release);
  dds::futex_wake_all(wake_);
}

// Lockstep, data thread: remember which writer answers for an accepted id. The data thread alone
// keeps seen_writer_, so the steady state (the same writers, period after period) takes no lock;
// only a writer new for its id takes the mutex shared with on_writer_left.
namespace {
loop::CommandWriters::Key key_of(const eprosima::fastrtps::rtps::InstanceHandle_t& writer) noexcept {
  loop::CommandWriters::Key key;
  const eprosima::fastrtps::rtps::octet* bytes = writer.value;
  std::copy(bytes, bytes + key.size(), key.begin());
  return key;
}
}  // namespace

void PlantNode::note_writer(std::int32_t id, const eprosima::fastrtps::rtps::InstanceHandle_t& writer) noexcept {
  const int slot = command_writers_.slot_of(id);  // the ids never change after construction
  if (slot < 0 || seen_writer_[static_cast<std::size_t>(slot)] == writer) return;
  seen_writer_[static_cast<std::size_t>(slot)] = writer;
  std::lock_guard<std::mutex> lock(writers_mutex_);
  command_writers_.note(id, key_of(writer));
}

// A command writer unmatched (matching thread): in lockstep, the ids it alone answered for are not
// waited for any more (loop::CommandWriters decides which).
void PlantNode::on_writer_left(const eprosima::fastrtps::rtps::InstanceHandle_t& writer) noexcept {
  if (realtime_) return;
  std::uint32_t bits = 0;
  {
    std::lock_guard<std::mutex> lock(writers_mutex_);
    bits = command_writers_.left(key_of(writer));
  }
  if (bits == 0) return;
  left_mask_.fetch_or(bits, std::memory_order_release);
  wake_.fetch_add(1, std::memory_order_release);
  dds::futex_wake_all(wake_);
}

void PlantNode::note_departures() noexcept {
  const std::uint32_t bits = left_mask_.exchange(0, std::memory_order_acq_rel);
  const auto& ids = core_.arbiter().parameters().controller_ids;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if ((bits & (1U << i)) != 0) lockstep_wait_.left(ids[i]);
  }
}

void PlantNode::drain_answers() noexcept {
  const std::uint64_t head = ring_head_.load(std::memory_order_acquire);
  std::uint64_t tail = ring_tail_.load(std::memory_order_relaxed);
  for (; tail < head; ++tail) {
    const loop::Answer& answer = ring_[tail % kRing];
    core_.offer(answer);
    lockstep_wait_.heard_from(answer.controller_id);
    compute_times_.add(answer.controller_id, answer.compute_time_ns);  // fixed bins: no allocation
  }
  ring_tail_.store(tail, std::memory_order_release);
}

void PlantNode::note_non_finite_answers() noexcept {
  const auto& ids = core_.arbiter().parameters().controller_ids;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::int64_t period = non_finite_period_[i].load(std::memory_order_acquire);
    if (period >= 0) lockstep_wait_.non_finite_answer(ids[i], period);
  }
}

void PlantNode::publish_arbitration(std::int32_t active, std::int32_t previous, std::uint64_t since,
                                    int reason) noexcept {
  arbitration_msg_.seq(arbitration_msg_.seq() + 1);
  arbitration_msg_.sim_time_s(static_cast<double>(since) * scenario_.control_period_s);
  arbitration_msg_.send_time_ns(dds::monotonic_ns());
  arbitration_msg_.active_controller_id(active);
  arbitration_msg_.previous_controller_id(previous);
  arbitration_msg_.since_period(since);
  arbitration_msg_.reason(reason);
  arbitration_writer_->write(&arbitration_msg_);
  live_active_.store(active, std::memory_order_relaxed);
}

void PlantNode::copy_new_events() noexcept {
  const loop::Arbiter& arbiter = core_.arbiter();
  std::uint32_t mask = 0;
  const auto& ids = arbiter.parameters().controller_ids;
  for (std::size_t i = 0; i < ids.size(); ++i) mask |= arbiter.registered(ids[i]) ? (1U << i) : 0U;
  registered_mask_.store(mask, std::memory_order_relaxed);
  for (int n = event_count_.load(std::memory_order_relaxed); n < arbiter.event_count(); ++n) {
    events_[static_cast<std::size_t>(n)] = arbiter.event(n);
    event_count_.store(n + 1, std::memory_order_release);
  }
}

LiveFigures PlantNode::live() const {
  LiveFigures figures;
  figures.periods = live_periods_.load(std::memory_order_relaxed);
  figures.sim_time_s = static_cast<double>(figures.periods) * scenario_.control_period_s;
  figures.deadline_misses = live_misses_.load(std::memory_order_relaxed);
  figures.active_id = live_active_.load(std::memory_order_relaxed);
  figures.served_by_standby = live_served_by_standby_.load(std::memory_order_relaxed);
  figures.promotion_requests = live_promotion_requests_.load(std::memory_order_relaxed);
  figures.slew_limited_periods = live_slew_limited_.load(std::memory_order_relaxed);
  const int n = event_count_.load(std::memory_order_acquire);
  for (int i = 0; i < n; ++i) figures.events.push_back(events_[static_cast<std::size_t>(i)]);
  const std::uint32_t mask = registered_mask_.load(std::memory_order_relaxed);
  const auto& ids = core_.arbiter().parameters().controller_ids;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if ((mask >> i) & 1U) {
      figures.controllers.push_back(ids[i]);
      const std::uint32_t flags = live_flags_[i].load(std::memory_order_relaxed);
      figures.controller_states.push_back(
          {ids[i], live_answers_[i].load(std::memory_order_relaxed), (flags & 1U) != 0, (flags & 2U) != 0});
    }
  }
  return figures;
}

bool PlantNode::wait_for_peers() {
  return dds::wait_until(
      [&] {
        // State readers of either topic: the controllers read state, the observers its copy.
        return dds::matched_readers(state_writer_) + dds::matched_readers(observed_state_writer_) >=
                   options_.expect_state_readers &&
               dds::matched_readers(metrics_writer_) >= options_.expect_metrics_readers &&
               dds::matched_readers(decision_writer_) >= (options_.expect_metrics_readers > 0 ? 1 : 0) &&
               dds::matched_writers(command_reader_) >= options_.expect_command_writers &&
               dds::matched_writers(monitor_reader_) >= (options_.expect_metrics_readers > 0 ? 1 : 0) &&
               (options_.expect_metrics_readers == 0 || monitor_ready_.load(std::memory_order_acquire));
      },
      options_.discovery_timeout_s);
}

// Lockstep flow control: stay within the window of the monitor's recorded rows. False: stop.
bool PlantNode::wait_for_monitor(std::uint64_t period) noexcept {
  const auto window = options_.expect_metrics_readers > 0 ? static_cast<std::uint64_t>(config_.lockstep_monitor_window) : 0;
  const std::int64_t give_up = dds::monotonic_ns() + static_cast<std::int64_t>(options_.lockstep_timeout_s * 1e9);
  const auto may_open = [&] {
    const std::uint64_t rows = monitor_rows_.load(std::memory_order_acquire);
    return loop::lockstep_may_open(period, rows, window, lockstep_resend_.resent_from(rows));
  };
  while (!may_open()) {
    if (dds::stop_requested()) return false;
    const std::uint32_t seen = monitor_wake_.load(std::memory_order_acquire);
    if (may_open()) break;
    const std::int64_t now = dds::monotonic_ns();
    if (now > give_up) break;  // a silent monitor does not stall the loop forever (it then loses rows)
    dds::futex_wait_until(monitor_wake_, seen, std::min(give_up, now + 100'000'000));
  }
  return true;
}

// Realtime: until the active has answered or the deadline. Lockstep: until every expected
// controller has answered (loop::LockstepWait); at the watchdog the missing ones count as dead.
void PlantNode::wait_for_answers(std::int64_t deadline_ns, RunFigures& figures) noexcept {
  const loop::Arbiter& arbiter = core_.arbiter();
  for (;;) {
    const std::uint32_t seen = wake_.load(std::memory_order_acquire);
    drain_answers();
    if (!realtime_) {
      note_non_finite_answers();
      note_departures();  // after the drain: a departed writer's last answers came before it left
    }
    const std::int64_t now = dds::monotonic_ns();
    bool done = true;
    if (realtime_) {
      done = arbiter.answered(arbiter.active()) || now >= deadline_ns;
    } else {
      done = lockstep_wait_.complete(arbiter, options_.faults);
      // A best-effort reader that matched after the write never got state k: write it again,
      // and the newest observer copy (k - 1) with it: trajgen may have missed that one, and
      // reference k can depend on it. Both writers' histories then grow alike (the window).
      if (!done && lockstep_resend_.due(now)) {
        state_writer_->write(&state_msg_);
        if (observed_msg_.seq() + 1 == state_msg_.seq()) observed_state_writer_->write(&observed_msg_);
      }
      if (!done && now >= deadline_ns) {
        lockstep_wait_.expire(arbiter, options_.faults);
        ++figures.watchdog_expiries;
        figures.controller_silent = true;
        done = true;
      }
      done = done || dds::stop_requested();
    }
    if (done) return;
    // Lockstep wakes for the next re-send, and every 100 ms to notice a stop request.
    dds::futex_wait_until(wake_, seen, realtime_ ? deadline_ns
                                                 : std::min({deadline_ns, lockstep_resend_.next_due_ns(), now + 100'000'000}));
  }
}

void PlantNode::publish_state(std::int64_t period, std::int64_t send_ns, std::int64_t wake_late_ns) noexcept {
  to_msg(core_.state(), static_cast<std::uint64_t>(period), core_.state().time_s, send_ns, state_msg_);
  set_timing(period > 0 ? latency_ns_[static_cast<std::size_t>(period - 1)] : -1, core_.arbiter().misses(),
             wake_late_ns, state_msg_);
  set_applied_torque(core_.last_applied(), state_msg_);
  state_writer_->write(&state_msg_);
  if (!realtime_) lockstep_resend_.written(period, send_ns);
}

void PlantNode::publish_decision(const loop::PeriodOutcome& o) noexcept {
  to_msg(o.period, o.time_s, dds::monotonic_ns(), o.decision, o.applied, o.active_after, decision_msg_);
  decision_writer_->write(&decision_msg_);
}

// Period k closed: the observers' copy of state k. Written now, no observer (trajgen, the monitor,
// the dashboard feed) wakes while the controller computes k (docs/dds.md, "Observers off the
// critical path"); the copy is state k as the controllers got it, stamps included.
void PlantNode::publish_observed_state() noexcept {
  observed_msg_ = state_msg_;
  observed_state_writer_->write(&observed_msg_);
}

// For the status thread (live()): the arbiter's figures after the period closed.
void PlantNode::publish_live() noexcept {
  const loop::Arbiter& arbiter = core_.arbiter();
  copy_new_events();
  live_misses_.store(arbiter.misses(), std::memory_order_relaxed);
  live_served_by_standby_.store(arbiter.served_by_standby(), std::memory_order_relaxed);
  live_promotion_requests_.store(arbiter.promotion_requests(), std::memory_order_relaxed);
  live_slew_limited_.store(arbiter.slew_limited_periods(), std::memory_order_relaxed);
  const auto& ids = arbiter.parameters().controller_ids;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    live_answers_[i].store(arbiter.answers(ids[i]), std::memory_order_relaxed);
    live_flags_[i].store((arbiter.eligible(ids[i]) ? 1U : 0U) | (arbiter.demoted(ids[i]) ? 2U : 0U),
                         std::memory_order_relaxed);
  }
}

// Realtime: sleeps until k's release and measures how late it woke. Lockstep: waits for the
// monitor's window. False: a stop was requested.
bool PlantNode::await_release(std::int64_t k, loop::RealtimeSchedule& schedule, std::int64_t wake_early_ns,
                              std::int64_t& wake_late_ns) noexcept {
  if (realtime_) {
    dds::sleep_then_spin_until_ns(schedule.release_ns(k), wake_early_ns);
    wake_late_ns = schedule.woke(k, dds::monotonic_ns()).late_ns;
  } else if (!wait_for_monitor(static_cast<std::uint64_t>(k))) {
    return false;
  }
  return !dds::stop_requested();
}

RunFigures PlantNode::run() {
  RunFigures figures;
  figures.clock = realtime_ ? loop::RunClock::kRealtime : loop::RunClock::kLockstep;
  const double period_s = scenario_.control_period_s;
  const auto period_ns = static_cast<std::int64_t>(std::llround(period_s * 1e9));
  const auto watchdog_ns = static_cast<std::int64_t>(options_.lockstep_timeout_s * 1e9);
  loop::RealtimeSchedule schedule(period_ns, static_cast<std::int64_t>(std::llround(options_.wake_early_s * 1e9)),
                                  options_.slip_after_periods, dds::monotonic_ns() + 2 * period_ns);
  core_.reset(scenario_.initial_state);
  publish_arbitration(core_.arbiter().active(), -1, 0, 0);
  const auto wake_early_ns = static_cast<std::int64_t>(std::llround(options_.wake_early_s * 1e9));
  // Every period's slack d_k - r_k = f·T (the same for every k, re-anchored or not).
  const std::int64_t slack_ns = schedule.deadline_ns(0, options_.deadline_fraction) - schedule.release_ns(0);
  for (std::int64_t k = 0; k < periods_; ++k) {
    std::int64_t wake_late_ns = 0;
    if (!await_release(k, schedule, wake_early_ns, wake_late_ns)) {
      figures.interrupted = true;
      break;
    }
    // Answers to k - 1 that arrived after it closed still prove their controller alive (standby
    // eligibility, a pending promotion): offer them while k - 1 is the arbiter's period.
    drain_answers();
    const std::int32_t asked = requested_active_.exchange(-1, std::memory_order_acq_rel);
    if (asked >= 0) core_.request_promotion(asked);  // pending in the arbiter until it takes effect
    const std::int32_t before = core_.arbiter().active();
    const std::int64_t send_ns = dds::monotonic_ns();
    if (core_.open(k, send_ns)) publish_arbitration(core_.arbiter().active(), before, static_cast<std::uint64_t>(k), 1);
    publish_state(k, send_ns, wake_late_ns);
    wait_for_answers(realtime_ ? schedule.deadline_ns(k, options_.deadline_fraction) : send_ns + watchdog_ns, figures);
    if (!realtime_ && dds::stop_requested()) {
      figures.interrupted = true;
      break;
    }
    const loop::PeriodOutcome& o = core_.close();
    if (o.decision.missed()) {  // loop/miss_cause.hpp: did the host or the loop lose k?
      figures.miss_causes.add(realtime_ ? loop::classify_miss(wake_late_ns, slack_ns) : loop::MissCause::kLoop);
    }
    if (o.decision.controller_id >= 0) latency_ns_[static_cast<std::size_t>(k)] = o.decision.received_ns - send_ns;
    if (o.failed_over()) publish_arbitration(o.active_after, o.opened_with, static_cast<std::uint64_t>(k + 1), 2);
    publish_decision(o);
    publish_observed_state();
    publish_live();
    figures.periods = static_cast<std::uint64_t>(k + 1);
    figures.sim_time_s = static_cast<double>(k + 1) * period_s;
    live_periods_.store(k + 1, std::memory_order_relaxed);
    if (o.diverged) {
      // Safe stop: no further torque is applied; the run ends here and says so.
      figures.diverged = true;
      figures.diverged_at_s = figures.sim_time_s;
      figures.safe_stop = true;
      break;
    }
  }
  figures.release_slips = schedule.slips();
  figures.slipped_periods = schedule.slipped_periods();
  finish(figures);
  return figures;
}

void PlantNode::finish(RunFigures& figures) {
  drain_answers();
  figures.decisions = core_.finish();
  copy_new_events();
  figures.decisions.promotion_requests = promotion_requests_.load();  // every request the listener took
  // The listener screened these before they reached the arbiter; a full ring counts as stale.
  loop::RejectionCounts& rejected = figures.decisions.rejected;
  rejected.non_finite += rejected_non_finite_.load();
  rejected.unknown_controller += rejected_unknown_.load();
  rejected.out_of_range += rejected_out_of_range_.load();
  rejected.stale += ring_overflows_.load();
  figures.plant_solver_fallbacks = static_cast<std::uint64_t>(plant_.fallback_steps());
  figures.torque_rate_limited_periods = static_cast<std::uint64_t>(plant_.rate_limited_periods());
  figures.lockstep_state_resends = lockstep_resend_.total();
  if (core_.command_loss().stopped()) figures.safe_stop = true;
  std::vector<std::int64_t> latencies;
  latencies.reserve(static_cast<std::size_t>(figures.periods));
  for (std::uint64_t k = 0; k < figures.periods; ++k) {
    if (latency_ns_[k] >= 0) latencies.push_back(latency_ns_[k]);
  }
  figures.latency = summarize_latency(latencies);
  figures.compute = compute_times_.summaries();
  if (figures.decisions.longest_gap_end >= 0) {
    for (auto k = static_cast<std::uint64_t>(figures.decisions.longest_gap_end) + 1; k < figures.periods; ++k) {
      if (latency_ns_[k] >= 0) ++figures.answered_after_longest_gap;
    }
  }
  dds::to_msg(figures, dds::monotonic_ns(), metrics_msg_);
  metrics_writer_->write(&metrics_msg_);
  // Let the monitor have every state, decision and the final figures before the participant goes away.
  observed_state_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(3, 0));
  decision_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(3, 0));
  metrics_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(3, 0));
}

}  // namespace scara::plant_node
