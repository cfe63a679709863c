#include "firmware/estimation/estimator_bank.hpp"

#include <atomic>
#include <cmath>

#include "firmware/math/elementary.hpp"

namespace windhover::estimation {

namespace {
constexpr Real kHalfPi = Real(1.5707963267948966);
constexpr Real kAccRange_mps2 = Real(30.0);

hal::Stage train_stage(nn::BatchTrainer<EstimatorNet, kBatchRowsPerUnit>::Phase p) noexcept {
  using Phase = nn::BatchTrainer<EstimatorNet, kBatchRowsPerUnit>::Phase;
  if (p == Phase::kSolve) return hal::Stage::kTrainSolve;
  if (p == Phase::kTrial) return hal::Stage::kTrainTrial;
  return hal::Stage::kTrainAccumulate;
}
}  // namespace

ModelLimits model_limits(const BankConfig& cfg) noexcept {
  ModelLimits lim;
  lim.thrust_coeff = cfg.vehicle.thrust_coeff_Ns2;
  lim.gravity_mps2 = control::kGravity_mps2;
  lim.mass_min_kg = cfg.mass_min_kg();
  lim.mass_max_kg = cfg.mass_max_kg();
  lim.dist_max_mps2 = cfg.dist_max_mps2;
  return lim;
}

NeuralEstimatorConfig<kNetInputs> mass_estimator_config(const BankConfig& cfg) noexcept {
  const nn::Range acc{-kAccRange_mps2, kAccRange_mps2};
  NeuralEstimatorConfig<kNetInputs> m;
  m.input_range = {acc, acc, nn::Range{Real(0.0), Real(1.0)}, nn::Range{Real(0.0), Real(1.0)}};
  m.target_range = {Real(0.0), cfg.mass_max_kg()};
  m.nominal = cfg.nominal_mass_kg();
  m.lo = cfg.mass_min_kg();
  m.hi = cfg.mass_max_kg();
  m.max_step = cfg.mass_step_kg();
  m.collect_ticks = cfg.collect_ticks;
  m.lm = cfg.lm;
  m.seed = cfg.seed;
  return m;
}

NeuralEstimatorConfig<kNetInputs> dist_estimator_config(const BankConfig& cfg,
                                                        std::uint64_t seed) noexcept {
  const nn::Range acc{-kAccRange_mps2, kAccRange_mps2};
  const nn::Range angle{-kHalfPi, kHalfPi};
  NeuralEstimatorConfig<kNetInputs> d;
  d.input_range = {acc, acc, angle, angle};
  d.target_range = {-cfg.dist_max_mps2, cfg.dist_max_mps2};
  d.nominal = 0.0;
  d.lo = -cfg.dist_max_mps2;
  d.hi = cfg.dist_max_mps2;
  d.max_step = cfg.dist_step_mps2;
  d.collect_ticks = cfg.collect_ticks;
  d.lm = cfg.lm;
  d.seed = seed;
  return d;
}

InputTaps::Inputs InputTaps::push(const PeriodData& p) noexcept {
  const Real cc = math::cos(p.pitch_start_rad) * math::cos(p.roll_start_rad);
  if (!have_history_) {
    acc_z_ = {p.acc_mps2[2], p.acc_mps2[2]};
    cc_ = {cc, cc};
    acc_x_ = {p.acc_mps2[0], p.acc_mps2[0]};
    acc_y_ = {p.acc_mps2[1], p.acc_mps2[1]};
    have_history_ = true;
  } else {
    acc_z_ = {p.acc_mps2[2], acc_z_[0]};
    cc_ = {cc, cc_[0]};
    acc_x_ = {p.acc_mps2[0], acc_x_[0]};
    acc_y_ = {p.acc_mps2[1], acc_y_[0]};
  }
  Inputs in;
  in.mass = {acc_z_[0], acc_z_[1], cc_[0], cc_[1]};
  in.dist_x = {acc_x_[0], acc_x_[1], p.pitch_start_rad, p.roll_start_rad};
  in.dist_y = {acc_y_[0], acc_y_[1], p.pitch_start_rad, p.roll_start_rad};
  return in;
}

EstimatorBank::EstimatorBank(const BankConfig& cfg) noexcept : cfg_(cfg), limits_(model_limits(cfg)) {
  last_.mass_kg = cfg.nominal_mass_kg();
  mass_.configure(mass_estimator_config(cfg));
  dist_x_.configure(dist_estimator_config(cfg, cfg.seed + 1));
  dist_y_.configure(dist_estimator_config(cfg, cfg.seed + 2));
  // One publication of the three at the end of each learn(job): a control part pre-empting
  // the learning sees the networks of one period, never some of them a period ahead.
  mass_.set_auto_publish(false);
  dist_x_.set_auto_publish(false);
  dist_y_.set_auto_publish(false);
  publish();
}

void EstimatorBank::publish() noexcept {
  const std::uint8_t back = static_cast<std::uint8_t>(front_ ^ 1u);
  mass_.stage(back);
  dist_x_.stage(back);
  dist_y_.stage(back);
  std::atomic_signal_fence(std::memory_order_release);  // the copies before the index
  front_ = back;
  mass_.on_published();
  dist_x_.on_published();
  dist_y_.on_published();
}

bool EstimatorBank::load_weights(const EstimatorNet::Params& m, const EstimatorNet::Params& x,
                                 const EstimatorNet::Params& y) noexcept {
  if (!m.allFinite() || !x.allFinite() || !y.allFinite()) return false;
  const bool ok = mass_.load_weights(m) && dist_x_.load_weights(x) && dist_y_.load_weights(y);
  publish();
  return ok;
}

BankEstimates EstimatorBank::hold() noexcept {
  learn();  // a job estimate() or hold() kept and nobody learnt
  return hold(pending_);
}

BankEstimates EstimatorBank::step(const PeriodData& p) noexcept {
  const BankEstimates e = estimate(p);
  learn();
  return e;
}

BankEstimates EstimatorBank::estimate(const PeriodData& p) noexcept {
  learn();  // a job estimate() or hold() kept and nobody learnt
  return estimate(p, pending_);
}

void EstimatorBank::learn(bool offline_on_hold) noexcept {
  const LearningJob job = pending_;
  pending_.kind = LearningJob::Kind::kNone;
  learn(job, offline_on_hold);
}

BankEstimates EstimatorBank::hold(LearningJob& job) noexcept {
  ++cnt_.held_ticks;
  job.kind = LearningJob::Kind::kHeld;
  job.tick = tick_;
  // The networks' clock is control ticks from the first period on, with or without a sample:
  // the collection lasts collect_ticks of flight (2 s), however many samples frame loss leaves.
  if (have_period_) ++tick_;
  return last_;
}

BankEstimates EstimatorBank::estimate(const PeriodData& p, LearningJob& job) noexcept {
  const InputTaps::Inputs in = taps_.push(p);

  // Simulate first (the estimates for this tick; learn() teaches them after the command) ...
  // The networks the learning last published: one read of the index for the three.
  const std::uint8_t slot = front_;
  std::atomic_signal_fence(std::memory_order_acquire);
  BankEstimates e;
  hal::enter_stage(probe_, hal::Stage::kMassForward);
  e.mass_kg = mass_.forward(in.mass, tick_, slot);
  hal::enter_stage(probe_, hal::Stage::kDistXForward);
  e.dist_x_mps2 = dist_x_.forward(in.dist_x, tick_, slot);
  hal::enter_stage(probe_, hal::Stage::kDistYForward);
  e.dist_y_mps2 = dist_y_.forward(in.dist_y, tick_, slot);
  e.mass_ready = mass_.published_ready(slot);
  e.dist_x_ready = dist_x_.published_ready(slot);
  e.dist_y_ready = dist_y_.published_ready(slot);
  job.kind = LearningJob::Kind::kPeriod;
  job.period = p;
  job.x_mass = mass_.input();
  job.x_dist_x = dist_x_.input();
  job.x_dist_y = dist_y_.input();
  job.tick = tick_;
  have_period_ = true;
  ++tick_;
  last_ = e;
  return e;
}

void EstimatorBank::learn(const LearningJob& job, bool offline_on_hold) noexcept {
  // A reset the control requested (a non-finite output) first: in lockstep it is this job's.
  bool changed = mass_.settle(job.tick);
  changed = dist_x_.settle(job.tick) || changed;
  changed = dist_y_.settle(job.tick) || changed;
  if (job.kind != LearningJob::Kind::kPeriod) {
    // A tick without a learning sample still advances an offline training under way: its data
    // set is complete, and a training that waited for sample ticks would stall for as long as
    // samples are scarce (frame loss), with the networks untrained.
    if (job.kind == LearningJob::Kind::kHeld && offline_on_hold) changed = schedule_batch(0) || changed;
    // A training under way is not published before it ends (its network is not online).
    if (changed) publish();
    return;
  }
  const PeriodData& p = job.period;
  // ... then teach the element of the period that just ended (Pseudocode 1).
  // With a shared trial budget, each network gets what the earlier ones left (at least one).
  int left = cfg_.online_trials_per_tick;
  const auto budget = [&left]() noexcept { return left > 0 ? left : (left == 0 ? 0 : 1); };
  hal::enter_stage(probe_, hal::Stage::kMassLearn);
  const int t_mass = mass_.learn(mass_target(p, limits_), job.x_mass, job.tick, mass_trainer_, budget());
  if (left > 0) left = left - t_mass > 0 ? left - t_mass : -1;
  hal::enter_stage(probe_, hal::Stage::kDistXLearn);
  const int t_x = dist_x_.learn(dist_x_target(p, limits_), job.x_dist_x, job.tick, dist_trainer_, budget());
  if (left > 0) left = left - t_x > 0 ? left - t_x : -1;
  hal::enter_stage(probe_, hal::Stage::kDistYLearn);
  const int t_y = dist_y_.learn(dist_y_target(p, limits_), job.x_dist_y, job.tick, dist_trainer_, budget());

  // Packing: what this tick's online learning cost, counted from its trials.
  const WorkCosts& wc = cfg_.work_costs;
  long online_cost = 0;
  if (t_mass > 0) online_cost += wc.mass_online + t_mass * wc.mass_trial;
  if (t_x > 0) online_cost += wc.dist_online + t_x * wc.dist_trial;
  if (t_y > 0) online_cost += wc.dist_online + t_y * wc.dist_trial;
  (void)schedule_batch(online_cost);
  publish();
}

bool EstimatorBank::schedule_batch(long online_cost) noexcept {
  const bool idle = batch_owner_ < 0;
  if (batch_owner_ < 0) {
    if (mass_.awaiting_batch()) {
      mass_.start_batch(batch_, cfg_.batch_schedule);
      batch_owner_ = 0;
    } else if (dist_x_.awaiting_batch()) {
      dist_x_.start_batch(batch_, cfg_.batch_schedule);
      batch_owner_ = 1;
    } else if (dist_y_.awaiting_batch()) {
      dist_y_.start_batch(batch_, cfg_.batch_schedule);
      batch_owner_ = 2;
    }
  }
  if (batch_owner_ < 0) return false;
  const nn::BatchSchedule& bs = cfg_.batch_schedule;
  if (bs.tick_budget > 0) {
    // Packing: units while their counted cost fits what the tick has left (none if nothing fits).
    const WorkCosts& wc = cfg_.work_costs;
    long left = bs.tick_budget - wc.tick_rest - online_cost - (idle ? wc.batch_start : 0);
    bool ran = false;
    while (!batch_.done()) {
      const long cost = batch_.next_unit_cost(wc.batch);
      // A unit larger than a whole tick's budget (a schedule cut too coarse for it) still runs
      // alone in a tick without online work, so that training ends; windhover-wcet shows its cost.
      if (cost > left && (ran || online_cost > 0 || cost <= bs.tick_budget - wc.tick_rest)) break;
      ran = true;
      left -= cost;
      if (probe_ != nullptr) probe_->enter(train_stage(batch_.phase()));
      (void)batch_.work(1);
      ++cnt_.batch_units;
    }
  } else {
    cnt_.batch_units += static_cast<std::uint32_t>(cfg_.batch_units_per_tick);
    // One unit at a time, so that a stage probe sees each unit's kind.
    for (int u = 0; u < cfg_.batch_units_per_tick && !batch_.done(); ++u) {
      if (probe_ != nullptr) probe_->enter(train_stage(batch_.phase()));
      (void)batch_.work(1);
    }
  }
  if (!batch_.done()) return false;
  const bool ok = batch_.stats().last != nn::LmOutcome::kNonFinite &&
                  batch_.stats().last != nn::LmOutcome::kMuLimit;
  if (batch_owner_ == 0) mass_.finish_batch(ok);
  if (batch_owner_ == 1) dist_x_.finish_batch(ok);
  if (batch_owner_ == 2) dist_y_.finish_batch(ok);
  batch_owner_ = -1;
  batch_.reset();
  return true;
}

BankCounters EstimatorBank::snapshot_counters() const noexcept {
  BankCounters c = cnt_;
  c.mass = mass_.counters();
  c.dist_x = dist_x_.counters();
  c.dist_y = dist_y_.counters();
  c.mass_training = mass_.training_status();
  c.dist_x_training = dist_x_.training_status();
  c.dist_y_training = dist_y_.training_status();
  return c;
}

}  // namespace windhover::estimation
