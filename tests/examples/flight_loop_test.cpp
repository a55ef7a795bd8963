// The flight loop of the FreeRTOS images (examples/freertos/flight_loop.hpp) on the host,
// without a kernel: the plant and controller jobs and their mailboxes driven tick by tick in
// schedules that miss deadlines, skip plant releases, lose, delay and refuse commands, tear
// mailbox reads and deliver non-finite samples. Each test checks the safe path and the return
// to control at both ends (the drives and the controller) against the bounds flight_loop.hpp
// and docs/embedded.md state.
#include "flight_loop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>

namespace spart::embedded {
namespace {

using Plant = PlantJob<double, 4>;
using Controller = ControllerJob<double, 4>;
using Samples = Mailbox<Sample<double, 4>>;
using Commands = Mailbox<Command<double, 4>>;

/// The two tasks on one core, tick by tick, in the order the images run them: at each tick the
/// plant's job if it is released (the highest priority), then the controller's if it is
/// released and the plant leaves it the CPU. A control job takes the ticks `job_ticks` gives
/// (0: it ends in its release's tick); one that ends at or after its deadline hands over the
/// safe command and skips to the next release ahead, as the images' task does. A plant job at
/// tick t for which `hang` gives h > 0 keeps the CPU until it ends in tick t + h: the plant's
/// releases t + 1 to t + h are skipped, and the controller runs only after its end.
class Schedule {
 public:
  explicit Schedule(SafePolicy policy = SafePolicy::joint_damping)
      : setup_(nps_setup<double>()), plant_(std::make_unique<Plant>(setup_, nps_drives<double>(policy))),
        controller_(std::make_unique<Controller>(setup_, nps_drives<double>(policy))) {
    plant_->start(sensed_);
  }

  std::function<std::uint32_t(std::uint32_t release)> job_ticks = [](std::uint32_t) { return 0u; };
  std::function<std::uint32_t(std::uint32_t tick)> hang = [](std::uint32_t) { return 0u; };
  /// Releases whose command is computed and on time but never reaches the mailbox.
  std::set<std::uint32_t> lost;
  /// Called after each plant job (the sample it published is in sensed()).
  std::function<void(std::uint32_t tick)> after_plant = [](std::uint32_t) {};
  /// Called after each hand-over (the command is in commanded()).
  std::function<void(std::uint32_t release)> after_hand_over = [](std::uint32_t) {};
  /// The controller's read of the samples fails at these releases (a read torn by publishes
  /// at every attempt, as Mailbox reports it).
  std::set<std::uint32_t> unreadable;

  /// Runs the ticks up to `end` (ms).
  void until(std::uint32_t end) {
    for (; tick_ <= end; ++tick_) {
      const std::uint32_t t = tick_;
      if (t > 0 && t == plant_release_) {
        ok_ = plant_->run(sensed_, commanded_, t) && ok_;
        EXPECT_EQ(plant_->tick(), t) << "the plant's arm must be at the tick of its job";
        after_plant(t);
        note_set_points();
        if (plant_->returns() != returns_seen_) {  // attributed to a hang that the episode began in or just after
          returns_seen_ = plant_->returns();
          const std::uint32_t began = plant_->episode_start();
          if (hang_end_ > 0 && began >= hang_start_ && began <= hang_end_ + control_period_ms &&
              t - hang_end_ > longest_return_after_hang_)
            longest_return_after_hang_ = t - hang_end_;
        }
        const std::uint32_t h = hang(t);
        plant_release_ = t + h + 1;
        if (h > 0) {
          blocked_until_ = t + h - 1;
          hang_start_ = t;
          hang_end_ = t + h;
        }
      }
      if (t > 0 && t <= blocked_until_) continue;  // the plant keeps the CPU
      controller_turn(t);
    }
  }

  Plant& plant() { return *plant_; }
  Controller& controller() { return *controller_; }
  Samples& sensed() { return sensed_; }
  Commands& commanded() { return commanded_; }
  bool ok() const { return ok_; }
  /// The longest time from the end of a plant hang to the return of a safe episode that began
  /// in it or within a control period after it (ms).
  std::uint32_t longest_return_after_hang() const { return longest_return_after_hang_; }
  /// Over the drives' set-points after the first return: the largest in proportion to its
  /// drive's limit, and the largest change from one millisecond to the next (N m; the commands
  /// change at their ticks, every 10 ms) between the returns and the next safe episode.
  double largest_share_of_limit() const { return largest_share_; }
  double largest_step() const { return largest_step_; }
  /// |end-effector - the task's point| in the plant's current state.
  double path_error() {
    auto& c = controller_->controller();
    c.sense(plant_->state());
    return c.path_error_at(static_cast<double>(plant_->tick()) / 1000.0);
  }

 private:
  /// A mailbox in place of the commands' one that drops what is published (a lost command).
  struct Drop {
    void publish(const Command<double, 4>&) {}
  };
  /// The samples' mailbox, or a read that fails.
  struct Reader {
    const Samples& box;
    bool fail;
    bool read(Sample<double, 4>& s) const { return !fail && box.read(s); }
  };

  void note_set_points() {
    const Eigen::Vector4d& tau = plant_->torques();
    if (plant_->returns() > 0 && !plant_->safe()) {
      const double share = tau.cwiseAbs().cwiseQuotient(plant_->drives().torque_limit).maxCoeff();
      if (share > largest_share_) largest_share_ = share;
      if (!was_safe_ && (tau - previous_).cwiseAbs().maxCoeff() > largest_step_)
        largest_step_ = (tau - previous_).cwiseAbs().maxCoeff();
    }
    was_safe_ = plant_->safe();
    previous_ = tau;
  }

  void controller_turn(std::uint32_t t) {
    if (!active_ && release_ <= t) {
      result_ = controller_->compute(Reader{sensed_, unreadable.count(release_) > 0}, release_);
      job_end_ = t + job_ticks(release_);
      active_ = true;
    }
    if (!active_ || job_end_ > t) return;
    const bool on_time = t - release_ < control_period_ms;
    if (on_time && result_ == ControlResult::ok && lost.count(release_)) {
      Drop drop;
      controller_->hand_over(result_, on_time, drop);
    } else {
      controller_->hand_over(result_, on_time, commanded_);
    }
    after_hand_over(release_);
    active_ = false;
    release_ = on_time ? release_ + control_period_ms
                       : release_ + ((t - release_) / control_period_ms + 1) * control_period_ms;
  }

  LoopSetup<double, 4> setup_;
  std::unique_ptr<Plant> plant_;
  std::unique_ptr<Controller> controller_;
  Samples sensed_;
  Commands commanded_;
  std::uint32_t tick_ = 0, blocked_until_ = 0, plant_release_ = 1, release_ = 0, job_end_ = 0;
  std::uint32_t hang_start_ = 0, hang_end_ = 0, returns_seen_ = 0, longest_return_after_hang_ = 0;
  ControlResult result_ = ControlResult::ok;
  bool active_ = false, ok_ = true, was_safe_ = false;
  Eigen::Vector4d previous_ = Eigen::Vector4d::Zero();
  double largest_share_ = 0, largest_step_ = 0;
};

/// The bounds of a return to control (flight_loop.hpp, docs/embedded.md) at both ends.
void expect_returned(Schedule& r, const char* what) {
  SCOPED_TRACE(what);
  EXPECT_TRUE(r.ok());
  Plant& p = r.plant();
  EXPECT_GT(p.safe_episodes(), 0u);
  EXPECT_EQ(p.returns(), p.safe_episodes()) << "every safe episode must end in a return";
  EXPECT_FALSE(p.safe());
  EXPECT_EQ(r.controller().recoveries(), p.returns());
  // Bumpless: the restarted controller's first command is the drives' safe command at the
  // sample's rates; it differs from what the drives hold at the return only by how much that
  // changed in one control period.
  EXPECT_LT(p.largest_return_jump(), 0.1) << "N m";
  EXPECT_LE(r.controller().settled_error(), return_path_error) << "m, after the returns' rejoining";
  EXPECT_GT(p.closest_to_limit(), 0.0) << "rad, joint " << p.closest_joint() + 1;
  EXPECT_LE(r.path_error(), final_path_error) << "m, at the end";
}

TEST(FlightLoop, NominalScheduleNeverGoesSafe) {
  Schedule r;
  r.until(3000);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.plant().safe_episodes(), 0u);
  EXPECT_EQ(r.plant().missed_commands(), 0u);
  EXPECT_EQ(r.plant().catch_ups(), 0u);
  EXPECT_EQ(r.controller().safe_commands(), 0u);
  EXPECT_LT(r.controller().controller().max_path_error(), 1.0e-3);  // the loop's own, as on the images
}

// ---- mailboxes ----------------------------------------------------------------------------

/// A value whose copy can be interrupted between its two halves (a preemption in the middle
/// of a reader's copy).
struct Torn {
  int first = 0, second = 0;
  static inline std::function<void()> between;  // called once per copy, while set
  Torn() = default;
  Torn(int a, int b) : first(a), second(b) {}
  Torn(const Torn& o) = default;
  Torn& operator=(const Torn& o) {
    first = o.first;
    if (between) {
      const auto f = std::move(between);
      between = nullptr;
      f();
    }
    second = o.second;
    return *this;
  }
};

TEST(FlightLoop, MailboxReadRetriesWhenPublishesTearItsCopy) {
  Mailbox<Torn> box;
  box.publish({1, 1});
  // Two publishes in the middle of the copy rewrite the slot being copied: the copy is half
  // old, half new. The reader must see the sequence move and copy again.
  Torn::between = [&] {
    box.publish({2, 2});
    box.publish({3, 3});
  };
  Torn out;
  ASSERT_TRUE(box.read(out));
  EXPECT_EQ(out.first, out.second) << "a torn value was returned";
  EXPECT_EQ(out.first, 3);
}

TEST(FlightLoop, MailboxReportsAReadTornAtEveryAttempt) {
  Mailbox<Torn> box;
  box.publish({1, 1});
  int publishes = 0;
  std::function<void()> tear = [&] {  // two publishes: the slot being copied is rewritten
    box.publish({publishes + 2, publishes + 2});
    box.publish({publishes + 3, publishes + 3});
    publishes += 2;
    Torn::between = tear;  // and the next attempt is torn too
  };
  Torn::between = tear;
  Torn out;
  EXPECT_FALSE(box.read(out, 4));
  EXPECT_EQ(publishes, 8);
  Torn::between = nullptr;
  EXPECT_TRUE(box.read(out));
  EXPECT_EQ(out.first, out.second);
}

TEST(FlightLoop, UnreadSampleGivesTheSafeCommandAndTheLoopReturns) {
  Schedule r;
  r.unreadable = {700};
  r.until(3000);
  EXPECT_EQ(r.controller().stale_samples(), 1u);
  EXPECT_EQ(r.controller().unread_samples(), 1u);
  EXPECT_EQ(r.controller().safe_commands(), 1u);
  EXPECT_EQ(r.plant().missed_commands(), 1u);  // the safe command instead of the one due at 710
  // Safe from the plant's job at 701, which reads the safe command, to the command at 720 (the
  // job at 710 sees the drives safe in its sample and takes over).
  EXPECT_EQ(r.plant().longest_episode_ms(), 19u);
  expect_returned(r, "a sample unread at 700 ms");
}

TEST(FlightLoop, UnreadCommandIsACommandMissingAtItsTick) {
  // The plant reads the commands at the start of its job; a read that fails there leaves the
  // command due in that job unapplied. The mailbox of the commands cannot fail the plant's read
  // on one core (the plant preempts its writer), so the test replaces it.
  const auto setup = nps_setup<double>();
  Plant plant(setup, nps_drives<double>());
  Controller controller(setup, nps_drives<double>());
  Samples sensed;
  Commands commanded;
  struct Failing {
    const Commands& box;
    std::uint32_t fail_at, now = 0;
    bool read(Command<double, 4>& c) const { return now != fail_at && box.read(c); }
  } failing{commanded, 510};
  plant.start(sensed);
  for (std::uint32_t t = 0; t <= 1000; ++t) {
    failing.now = t;
    if (t > 0) {
      ASSERT_TRUE(plant.run(sensed, failing, t));
    }
    if (t % control_period_ms == 0) controller.hand_over(controller.compute(sensed, t), true, commanded);
  }
  EXPECT_EQ(plant.unread_commands(), 1u);
  EXPECT_EQ(plant.missed_commands(), 1u);
  EXPECT_EQ(plant.safe_episodes(), 1u);
  EXPECT_EQ(plant.returns(), 1u);
  EXPECT_EQ(plant.longest_episode_ms(), 10u);  // safe at 510, back at 520: sample 510 says so
  EXPECT_EQ(plant.refused_commands(), 0u);
  EXPECT_EQ(controller.recoveries(), 1u);
  EXPECT_LT(plant.largest_return_jump(), 0.1);
}

// ---- the controller ----------------------------------------------------------------------

TEST(FlightLoop, SamplesUpToTwoTicksOldAreUsedOlderOnesAreStale) {
  const auto setup = nps_setup<double>();
  Plant plant(setup, nps_drives<double>());
  Samples sensed;
  plant.start(sensed);
  for (std::uint32_t t = 1; t <= 98; ++t) ASSERT_TRUE(plant.run(sensed, Commands{}, t));
  for (const std::uint32_t release : {98u, 99u, 100u}) {
    Controller c(setup, nps_drives<double>());
    EXPECT_EQ(c.compute(sensed, release), ControlResult::ok) << release;
  }
  Controller c(setup, nps_drives<double>());
  EXPECT_EQ(c.compute(sensed, 101), ControlResult::stale_sample);
}

TEST(FlightLoop, NonFiniteStateLeavesTheJointReferenceAsItWas) {
  // A step on a non-finite state fails, and the joint reference must not take its rates: a NaN
  // in it would make every later step fail. Then a finite state is controlled again.
  const auto setup = nps_setup<double>();
  for (const int field : {0, 1}) {  // a joint angle, a joint rate
    SCOPED_TRACE(field == 0 ? "a non-finite joint angle" : "a non-finite joint rate");
    ArmController<double, 4> c(setup);
    auto x = ArmController<double, 4>::initial_state(setup);
    x.joint_rates << 0.1, -0.1, 0.2, 0.1;
    c.sense(x);
    ASSERT_TRUE(c.control(0.0, 0.0));
    ASSERT_TRUE(c.control(0.01, 0.01));
    const Eigen::Vector4d before = c.joint_reference();
    auto bad = x;
    (field == 0 ? bad.joint_positions(1) : bad.joint_rates(1)) = std::numeric_limits<double>::quiet_NaN();
    c.sense(bad);
    EXPECT_FALSE(c.control(0.02, 0.01));
    EXPECT_EQ(c.joint_reference(), before);
    c.sense(x);
    EXPECT_TRUE(c.control(0.03, 0.01));
    EXPECT_TRUE(c.torques().allFinite());
    EXPECT_TRUE(c.joint_reference().allFinite());
  }
}

TEST(FlightLoop, RejoinStartsAtTheMeasuredStateAndEndsOnTheTask) {
  const Eigen::Vector3d e(0.02, -0.01, 0), de(-0.1, 0.05, 0), dde(0.4, 0.2, 0);
  const auto offset = [](const Rejoin<double>& r, double t, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    p.setZero();
    v.setZero();
    if (r.active(t)) r.add(t, p, v);
  };
  Rejoin<double> r;
  EXPECT_FALSE(r.active(0.0));
  r.start(1.0, e, de, dde, 0.3, 0.3);
  Eigen::Vector3d p, v, p2, v2;
  offset(r, 1.0, p, v);
  EXPECT_LT((p - e).norm(), 1e-15);
  EXPECT_LT((v - de).norm(), 1e-15);
  const double h = 1e-6;
  offset(r, 1.0 + h, p2, v2);
  // forward difference: h/2 times the jerk (a few m/s^3 for this blend) plus rounding ~1e-11
  EXPECT_LT(((v2 - v) / h - dde).norm(), 1e-4) << "the acceleration at the start";
  const double end = r.end();
  EXPECT_NEAR(end - 1.0, r.window(), 1e-15);
  offset(r, end - h, p, v);
  EXPECT_LT(p.norm(), 1e-12);
  EXPECT_LT(v.norm(), 1e-8);
  EXPECT_FALSE(r.active(end));

  // Without the acceleration part, the window is the shortest in which the position and
  // velocity parts need at most 0.3 m/s^2: the largest acceleration over it is at the bound.
  r.start(0.0, e, de, Eigen::Vector3d::Zero(), 0.3, 0.3);
  EXPECT_GT(r.window(), 0.3);
  double largest = 0;
  const double step = r.window() / 2000;
  for (int k = 1; k < 2000; ++k) {
    Eigen::Vector3d a, b, c, va, vb, vc;
    offset(r, (k - 1) * step, a, va);
    offset(r, k * step, b, vb);
    offset(r, (k + 1) * step, c, vc);
    largest = std::max(largest, ((a - 2 * b + c) / (step * step)).norm());
  }
  EXPECT_LE(largest, 0.3) << "m/s^2";
  EXPECT_GT(largest, 0.3 * 0.7) << "m/s^2: the window is not much longer than needed";
  // A small difference rejoins in the shortest window.
  r.start(0.0, 1e-4 * e, 1e-4 * de, Eigen::Vector3d::Zero(), 0.3, 0.3);
  EXPECT_DOUBLE_EQ(r.window(), 0.3);
}

TEST(FlightLoop, NonFiniteSampleGivesTheSafeCommandAndTheLoopReturns) {
  Schedule r;
  // Sample 800 as a faulty sensor would give it: the controller's job at 800 must refuse it.
  r.after_plant = [&](std::uint32_t t) {
    if (t != 800) return;
    Sample<double, 4> s;
    ASSERT_TRUE(r.sensed().read(s));
    s.state.joint_rates(2) = std::numeric_limits<double>::quiet_NaN();
    r.sensed().publish(s);
  };
  r.until(3000);
  EXPECT_EQ(r.controller().failed_steps(), 1u);
  EXPECT_EQ(r.controller().safe_commands(), 1u);
  EXPECT_TRUE(r.controller().controller().joint_reference().allFinite());
  expect_returned(r, "a non-finite sample at 800 ms");
}

// ---- late control jobs, lost, stale and refused commands --------------------------------

class Policies : public ::testing::TestWithParam<SafePolicy> {};

TEST_P(Policies, LateControlJobsGiveTheSafeCommandAndTheLoopReturnsBumplessly) {
  Schedule r(GetParam());
  const std::set<std::uint32_t> late = {500, 1000, 1500, 2000};  // accelerating, fastest, braking, at the end
  r.job_ticks = [&](std::uint32_t release) { return late.count(release) ? 25u : 0u; };
  r.until(3000);
  Controller& c = r.controller();
  EXPECT_EQ(c.late_jobs(), 4u);
  EXPECT_EQ(c.safe_commands(), 4u);
  EXPECT_EQ(c.recoveries(), 4u);
  // Each job ends 25 ms after its release: its command is not handed over, the drives go safe
  // at its deadline and the next release ahead (30 ms after) returns at its deadline.
  EXPECT_EQ(r.plant().safe_episodes(), 4u);
  EXPECT_EQ(r.plant().longest_episode_ms(), 30u);
  expect_returned(r, "four late control jobs");
  if (GetParam() == SafePolicy::joint_damping) {
    EXPECT_LT(r.plant().largest_energy_ratio(), 1.0) << "the damping takes energy out of the arm";
  } else {
    EXPECT_NEAR(r.plant().largest_energy_ratio(), 1.0, 1e-6) << "with zero torque the arm coasts";
  }
}

TEST_P(Policies, LostStaleAndRefusedCommandsKeepTheDrivesSafeUntilATimelyCommand) {
  Schedule r(GetParam());
  r.lost = {600};  // computed, on time, never published
  Command<double, 4> old;
  r.after_hand_over = [&](std::uint32_t release) {
    if (release == 1190) old = r.controller().command();  // apply at 1200
    if (release == 1200) r.commanded().publish(old);     // delivered again, for the tick before
  };
  r.until(3000);
  Plant& p = r.plant();
  // 610: missing (lost), safe; 620: the command from sample 610 takes over (that sample says
  // the drives are safe). 1210: the stale command is not the one due: missing, safe; 1220 back.
  EXPECT_EQ(p.missed_commands(), 2u);
  EXPECT_EQ(p.refused_commands(), 0u);
  EXPECT_EQ(p.safe_episodes(), 2u);
  EXPECT_EQ(p.longest_episode_ms(), 10u);
  EXPECT_EQ(r.controller().safe_commands(), 0u);  // the controller saw no trouble of its own
  expect_returned(r, "a lost and a stale command");
}

TEST(FlightLoop, CommandFromASampleBeforeTheDrivesWentSafeIsRefused) {
  // The plant's job at 609 ends in tick 610, whose release it skips. The control job released
  // at 610 runs before the plant's next job, on sample 609 (one tick old, in which the drives
  // are not safe), and its command for 620 replaces the one due at 610 before the plant read
  // it: the drives go safe at 610 in the plant's catch-up at 611. The command for 620 was not
  // computed to take over from the safe command: they refuse it. The job at 620 sees the
  // drives safe in its sample, and its command takes over at 630.
  Schedule r;
  r.hang = [](std::uint32_t t) { return t == 609 ? 1u : 0u; };
  r.until(3000);
  Plant& p = r.plant();
  EXPECT_EQ(p.missed_commands(), 1u);
  EXPECT_EQ(p.refused_commands(), 1u);
  EXPECT_EQ(p.longest_episode_ms(), 20u);
  expect_returned(r, "a command computed before the drives went safe");
}

// ---- plant overruns -----------------------------------------------------------------------

TEST_P(Policies, PlantOverrunsAreCaughtUpAndTheLoopReturnsWithinThreePeriods) {
  Schedule r(GetParam());
  // Bursts of 16 skipped releases at different phases of the control period, in the maneuver
  // and after it, and one of 150 at its fastest, which the rejoining brings back to the path.
  const std::map<std::uint32_t, std::uint32_t> bursts = {{503, 16}, {1003, 150}, {1607, 16}, {2100, 16}};
  r.hang = [&](std::uint32_t t) {
    const auto b = bursts.find(t);
    return b == bursts.end() ? 0u : b->second;
  };
  r.until(3600);
  Plant& p = r.plant();
  EXPECT_EQ(p.catch_ups(), 4u);  // each burst's next job integrates the missed milliseconds
  EXPECT_GT(r.controller().stale_samples() + r.controller().late_jobs(), 0u);
  EXPECT_LE(r.longest_return_after_hang(), 3 * control_period_ms) << "ms from the end of a burst to the return";
  expect_returned(r, "plant overruns");
}

TEST(FlightLoop, LongEpisodeRejoinsTheTaskWithinTheDrivesLimits) {
  // 200 ms without a readable sample while the maneuver brakes: the damped arm falls 6 mm
  // behind its task. The return rejoins the task's point over a window sized for 0.3 m/s^2 more
  // than the task's own acceleration: the drives stay clear of their limits and the set-points
  // change smoothly (the maneuver's own change per control period is at most 0.39 N m).
  Schedule r;
  for (std::uint32_t release = 1400; release < 1600; release += control_period_ms) r.unreadable.insert(release);
  r.until(3500);
  EXPECT_EQ(r.controller().unread_samples(), 20u);
  EXPECT_GT(r.controller().longest_rejoin(), 0.5) << "s: sized by the deviation, above the shortest 0.3 s";
  EXPECT_LT(r.largest_share_of_limit(), 0.9);
  EXPECT_LT(r.largest_step(), 2.0) << "N m in one control period";
  expect_returned(r, "a 200 ms episode while braking");
}

TEST_P(Policies, FrequentEpisodesDoNotHoldTheArmOffItsTask) {
  // A 20 ms episode every 100 ms of the maneuver (the pattern of the test above): each return
  // restarts the controller, and a restart inside an earlier rejoining window keeps that
  // window, so that the reference keeps going to the task instead of restarting near the arm.
  Schedule r(GetParam());
  r.hang = [](std::uint32_t t) { return t % 100 == 9 && t < 2000 ? 1u : 0u; };
  double worst = 0;
  r.after_plant = [&](std::uint32_t t) {
    if (t % control_period_ms == 0) worst = std::max(worst, r.path_error());
  };
  r.until(3000);
  EXPECT_EQ(r.plant().safe_episodes(), 20u);
  EXPECT_EQ(r.plant().refused_commands(), 20u);
  EXPECT_LT(worst, 0.02) << "m off the task";
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.plant().returns(), r.plant().safe_episodes());
  EXPECT_LT(r.plant().largest_return_jump(), 0.5) << "N m";
  EXPECT_LE(r.path_error(), final_path_error) << "m, at the end";
}

INSTANTIATE_TEST_SUITE_P(SafePolicy, Policies, ::testing::Values(SafePolicy::joint_damping, SafePolicy::zero_torque),
                         [](const ::testing::TestParamInfo<SafePolicy>& i) {
                           return i.param == SafePolicy::joint_damping ? "JointDamping" : "ZeroTorque";
                         });

// ---- the safe command on a fast arm -------------------------------------------------------

struct Stop {
  double pushed = 0;         // joint 4's set-point while it was commanded, N m
  double largest_share = 0;  // of a drive's limit, over the safe episode
  double rate_at_start = 0;  // joint 4's, rad/s
  double closest = 0;        // to a joint limit, rad
  double energy_rise = 0;    // largest rise of the kinetic energy over one step of the episode, J
  double energy_ratio = 0;   // at the end of the run over the start of the episode
  double largest_rate_at_end = 0;
};

/// Joint 4 driven towards its upper limit (115 deg) at its drive's limit (2 N m) for 250 ms,
/// then no command: the drives go safe with the joint at about three times the maneuver's
/// fastest joint rate, 0.3 rad before the limit.
Stop stop_a_fast_arm(SafePolicy policy) {
  const auto setup = nps_setup<double>();
  Plant plant(setup, nps_drives<double>(policy));
  Samples sensed;
  Commands commanded;
  plant.start(sensed);
  Stop s;
  double energy = 0, start_energy = 0;
  bool safe = false;
  for (std::uint32_t t = 1; t <= 1500; ++t) {
    if (t % control_period_ms == 0 && t <= 250) {
      Command<double, 4> c;
      c.apply_at = t;
      c.torques << 0, 0, 0, 10;  // more than the drive gives: it saturates at 2 N m
      commanded.publish(c);
    }
    EXPECT_TRUE(plant.run(sensed, commanded, t));
    if (!plant.safe()) {
      s.pushed = plant.torques()(3);
      continue;
    }
    s.largest_share = std::max(s.largest_share, plant.torques().cwiseAbs().cwiseQuotient(plant.drives().torque_limit).maxCoeff());
    FloatingBaseState<double, 4> x = plant.state();
    const double e = [&] {
      KinematicsData<double, 4> kin(setup.arm.model);
      update_kinematics(setup.arm.model, kin, x.base_rotation(), x.base_position, x.joint_positions, x.base_velocity,
                        x.joint_rates);
      return kinetic_energy(setup.arm.model, kin);
    }();
    if (!safe) {
      safe = true;
      s.rate_at_start = x.joint_rates(3);
      start_energy = e;
    } else if (e - energy > s.energy_rise) {
      s.energy_rise = e - energy;
    }
    energy = e;
  }
  s.closest = plant.closest_to_limit();
  s.energy_ratio = energy / start_energy;
  s.largest_rate_at_end = plant.state().joint_rates.cwiseAbs().maxCoeff();
  return s;
}

TEST(FlightLoop, JointDampingStopsAFastArmBeforeItsJointLimit) {
  const Stop s = stop_a_fast_arm(SafePolicy::joint_damping);
  EXPECT_EQ(s.pushed, 2.0) << "N m: a command beyond the drive's limit is saturated";
  EXPECT_GT(s.rate_at_start, 0.9) << "rad/s: the arm must be moving fast when the episode starts";
  // At 0.9 rad/s and more, joint 4's damping (2 N m s/rad) asks for more than its drive's 2 N m.
  EXPECT_LE(s.largest_share, 1.0) << "of a drive's limit: the safe command is saturated too";
  EXPECT_GT(s.closest, 0.02) << "rad: never past a joint limit";
  EXPECT_LT(s.energy_rise, 1e-9) << "J: the damping never adds energy";
  EXPECT_LT(s.energy_ratio, 0.01) << "of the energy at the start, 1.25 s later";
  EXPECT_LT(s.largest_rate_at_end, 0.05) << "rad/s, 1.25 s later";
}

TEST(FlightLoop, ZeroTorqueLetsTheSameArmCoastPastItsLimit) {
  // The same episode with the other policy: what the damping prevents.
  const Stop s = stop_a_fast_arm(SafePolicy::zero_torque);
  EXPECT_GT(s.rate_at_start, 0.9);
  EXPECT_LT(s.closest, -0.3) << "rad past the limit";
  EXPECT_NEAR(s.energy_ratio, 1.0, 1e-6) << "the arm coasts: its kinetic energy stays";
}

}  // namespace
}  // namespace spart::embedded
