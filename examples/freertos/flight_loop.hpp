// The control loop of the FreeRTOS images as two jobs that exchange data the way tasks of a
// flight computer do, with no RTOS in this file: the host runs the jobs one after the other in
// the order of the schedule (reference.cpp, tests/examples/flight_loop_test.cpp), the images
// run them as tasks (main.cpp).
//
// Time is the kernel's tick (1 ms), shared by both jobs. The plant job released at tick m brings
// the simulated arm to time m and publishes its state as sample m. The controller's job
// released at tick 10k reads the newest sample and publishes its torques tagged "apply at tick
// 10k + 10", its deadline; the drives apply a command at the tick of its tag (logical execution
// time). So the torques applied never depend on how long a control job took, only on whether it
// met its deadline: the images and the host give the same numbers. A plant job that ends late
// skips the releases it overran, and its next job integrates the milliseconds it missed: the
// simulated arm never falls behind the tick, and samples and commands keep their meaning.
//
// When the controller cannot command the arm (a late job, a stale or unreadable sample, a
// failed solve, a command missing at its tick), the drives hold the safe command of the flight
// loop's SafePolicy: joint-rate damping by default. The episode ends with the first on-time
// command computed to take over from it: the controller restarts from the measured state and
// from the drives' safe command, so that the torque does not jump (docs/embedded.md, "The
// return to control").
#pragma once

#include "control_loop.hpp"

#include <atomic>
#include <cstdint>
#include <limits>

namespace spart::embedded {

/// The latest value of T, written by one task and read by others on the same core. Two slots
/// and a sequence number: the writer fills the slot after the published one, then publishes it
/// by advancing the sequence. A reader that preempts the writer reads the published slot,
/// whole. A reader preempted by the writer may find its slot rewritten (by the second publish
/// during its copy): it checks that the sequence did not move and otherwise copies again, at
/// most `attempts` times (a bounded loop: read() then reports failure). The same check makes
/// it safe for any number of publishes during a copy.
template <class T>
class Mailbox {
 public:
  void publish(const T& value) noexcept {
    const std::uint32_t next = sequence_.load(std::memory_order_relaxed) + 1u;
    slots_[next & 1u] = value;
    sequence_.store(next, std::memory_order_release);
  }

  bool read(T& out, int attempts = 4) const noexcept {
    for (int i = 0; i < attempts; ++i) {
      const std::uint32_t s = sequence_.load(std::memory_order_acquire);
      out = slots_[s & 1u];
      std::atomic_thread_fence(std::memory_order_acquire);
      if (sequence_.load(std::memory_order_relaxed) == s) return true;
    }
    return false;
  }

 private:
  T slots_[2] = {};
  std::atomic<std::uint32_t> sequence_{0};
};

/// The sensed state, as the plant publishes it, with the drives' mode.
template <class Scalar, int N>
struct Sample {
  std::uint32_t tick = 0;  ///< the tick (ms since the start) whose state this is
  FloatingBaseState<Scalar, N> state{};
  bool drives_safe = false;  ///< the drives hold their safe command (not the controller's)
};

/// Joint torques, as the controller publishes them.
template <class Scalar, int N>
struct Command {
  std::uint32_t apply_at = 0;  ///< the tick from which they apply (the control job's deadline)
  VectorN<Scalar, N> torques = VectorN<Scalar, N>::Zero();
  bool safe = false;     ///< the safe command: the drives' SafePolicy from the plant job that reads it
  bool resumes = false;  ///< computed to take over from the drives' safe command (a return)
};

inline constexpr std::uint32_t plant_period_ms = 1;
inline constexpr std::uint32_t control_period_ms = 10;
/// The images run 10 simulated seconds.
inline constexpr std::uint32_t run_ms = 10000;
/// The oldest sample a control job uses, in ticks before its release: the plant may have
/// skipped the release's own tick (a job that ended late). An older sample is stale.
inline constexpr std::uint32_t max_sample_age_ms = 2;
/// The longest step the plant integrates at once when it catches up after skipped releases:
/// the cost of the catch-up stays bounded (one RK4 step per 5 ms missed, and one more at each
/// tick where a command was due).
inline constexpr std::uint32_t plant_max_step_ms = 5;

/// What a return to control achieves, checked by the images (status 2) and the host test: from
/// the end of each return's rejoining window on, the path error stays within
/// return_path_error (m; the loop's own largest, as the path comes to rest, is 1.0 mm), and at
/// the end of the run the end-effector is within final_path_error (m) of the task's end point.
inline constexpr double return_path_error = 2e-3;
inline constexpr double final_path_error = 1e-4;

/// What the drives do while they hold the safe command.
enum class SafePolicy : std::uint8_t {
  joint_damping,  ///< tau = -D qdot from the measured joint rates, every step, saturated
  zero_torque,    ///< tau = 0: the arm coasts
};

/// The arm's drives: their torque limits and their safe command (nps_drives for the NPS arm).
template <class Scalar, int N>
struct Drives {
  /// N m per joint; every set-point is saturated to it (default: none).
  VectorN<Scalar, N> torque_limit = VectorN<Scalar, N>::Constant(std::numeric_limits<Scalar>::infinity());
  VectorN<Scalar, N> damping = VectorN<Scalar, N>::Zero();  ///< D of joint_damping, N m s / rad per joint
  SafePolicy policy = SafePolicy::joint_damping;
};

/// Set-points within the drives' torque limits (N m).
template <class Scalar, int N>
VectorN<Scalar, N> saturated(const Drives<Scalar, N>& drives, const VectorN<Scalar, N>& tau) noexcept {
  return tau.cwiseMin(drives.torque_limit).cwiseMax(-drives.torque_limit);
}

/// The drives' safe command at the given joint rates (N m).
template <class Scalar, int N>
VectorN<Scalar, N> safe_torques(const Drives<Scalar, N>& drives, const VectorN<Scalar, N>& rates) noexcept {
  if (drives.policy == SafePolicy::zero_torque) return VectorN<Scalar, N>::Zero();
  return saturated(drives, VectorN<Scalar, N>(-drives.damping.cwiseProduct(rates)));
}

/// The NPS arm's drives: limits about twice the largest torques of the maneuver (6.9, 5.5, 3.2
/// and 0.9 N m); damping of about 2.8/s on each joint's effective inertia on the free-floating
/// base (5.4, 4.4, 1.7 and 0.75 kg m^2 at the start), so that it does not saturate at the
/// maneuver's joint rates (up to 0.36 rad/s).
template <class Scalar>
Drives<Scalar, 4> nps_drives(SafePolicy policy = SafePolicy::joint_damping) {
  Drives<Scalar, 4> d;
  d.torque_limit << Scalar(14), Scalar(11), Scalar(6.5), Scalar(2);
  d.damping << Scalar(15), Scalar(12), Scalar(5), Scalar(2);
  d.policy = policy;
  return d;
}

/// The plant task's job: the simulated arm and its drives, standing in for the hardware.
template <class Scalar, int N>
class PlantJob {
 public:
  /// The joints' position limits are the model's (nps_arm: +-90 deg for joint 1, +-115 deg for
  /// the others).
  PlantJob(const LoopSetup<Scalar, N>& setup, const Drives<Scalar, N>& drives) : plant_(setup), drives_(drives) {
    for (const Body<Scalar>& b : plant_.model().bodies()) {
      if (b.coordinate < 0) continue;
      lower_(b.coordinate) = b.limits.lower;
      upper_(b.coordinate) = b.limits.upper;
    }
    note_limits();
  }

  /// Publishes sample 0 (before the tasks start).
  void start(Mailbox<Sample<Scalar, N>>& sensed) noexcept { sensed.publish({0, plant_.state(), safe_}); }

  /// The job released at tick `now`: reads the newest command, brings the arm from its last
  /// tick to `now` (one step per millisecond; after skipped releases the missed milliseconds,
  /// in steps of at most plant_max_step_ms), then publishes sample `now`.
  ///  - A drive holds its set-point until a newer one is due.
  ///  - At each tick where a command is due (the multiples of control_period_ms) the drives take
  ///    the command read if it is the one for that tick (and, while they hold their safe
  ///    command, if it was computed to take over from it); otherwise they go to their safe
  ///    command, until such a command arrives in time.
  ///  - A safe command read puts them in safe mode from `now`.
  /// False when a step failed, or `now` is before the plant's own tick (nothing is integrated).
  /// `sensed` and `commanded` are the mailboxes, or any type with their publish() and read()
  /// (the host test's, which fail reads on demand).
  template <class Samples, class Commands>
  bool run(Samples& sensed, const Commands& commanded, std::uint32_t now) noexcept {
    if (static_cast<std::int32_t>(now - tick_) < 0) return false;
    Command<Scalar, N> c;
    const bool read = commanded.read(c);
    if (!read) ++unread_commands_;
    bool ok = true;
    if (now - tick_ > plant_period_ms) ++catch_ups_;
    while (tick_ != now) {
      std::uint32_t next = tick_ + (now - tick_ < plant_max_step_ms ? now - tick_ : plant_max_step_ms);
      if (next - tick_ > due_ - tick_) next = due_;  // (differences: right across the tick's wrap)
      if (safe_) {
        hold_safe_command();
        safe_ms_ += next - tick_;
      }
      ok = plant_.step(Scalar(next - tick_) / Scalar(1000), torques_) && ok;
      tick_ = next;
      note_limits();
      if (tick_ == due_) {
        if (read && !c.safe && c.apply_at == due_ && (!safe_ || c.resumes)) {
          apply(c.torques);
        } else {
          if (read && !c.safe && c.apply_at == due_) ++refused_commands_;
          else ++missed_commands_;
          enter_safe();
        }
        due_ += control_period_ms;
      }
    }
    if (read && c.safe) enter_safe();
    sensed.publish({tick_, plant_.state(), safe_});
    return ok;
  }

  std::uint32_t tick() const noexcept { return tick_; }
  const FloatingBaseState<Scalar, N>& state() const noexcept { return plant_.state(); }
  const Drives<Scalar, N>& drives() const noexcept { return drives_; }
  /// The drives' set-points over the last step (N m).
  const VectorN<Scalar, N>& torques() const noexcept { return torques_; }
  bool safe() const noexcept { return safe_; }

  /// Milliseconds integrated under the safe command, how many times it began and ended (a
  /// command applied after it), and the longest episode that ended (ms).
  std::uint32_t safe_ms() const noexcept { return safe_ms_; }
  std::uint32_t safe_episodes() const noexcept { return safe_episodes_; }
  std::uint32_t returns() const noexcept { return returns_; }
  std::uint32_t longest_episode_ms() const noexcept { return longest_episode_ms_; }
  /// The tick at which the last safe episode began.
  std::uint32_t episode_start() const noexcept { return episode_start_; }
  /// Ticks at which the controller's command was due and had not arrived; and at which it had,
  /// but the drives held their safe command and it was not computed to take over from it.
  std::uint32_t missed_commands() const noexcept { return missed_commands_; }
  std::uint32_t refused_commands() const noexcept { return refused_commands_; }
  /// Jobs whose command read failed, and jobs that integrated more than one millisecond.
  std::uint32_t unread_commands() const noexcept { return unread_commands_; }
  std::uint32_t catch_ups() const noexcept { return catch_ups_; }
  /// Over the episodes that ended: the largest change of a set-point from the safe command to
  /// the command after it (N m), and the largest ratio of the arm's kinetic energy at the end of
  /// an episode to that at its start (joint damping: below 1; zero torque: 1).
  Scalar largest_return_jump() const noexcept { return largest_return_jump_; }
  Scalar largest_energy_ratio() const noexcept { return largest_energy_ratio_; }
  /// The smallest distance of a joint from its position limits over the run (rad; negative:
  /// past a limit), and the joint (0-based).
  Scalar closest_to_limit() const noexcept { return closest_to_limit_; }
  int closest_joint() const noexcept { return closest_joint_; }

 private:
  void enter_safe() noexcept {
    if (safe_) return;
    safe_ = true;
    ++safe_episodes_;
    episode_start_ = tick_;
    entry_energy_ = plant_.kinetic_energy();
  }

  /// The safe set-point from the measured joint rates.
  void hold_safe_command() noexcept { torques_ = safe_torques(drives_, plant_.state().joint_rates); }

  void apply(const VectorN<Scalar, N>& torques) noexcept {
    const VectorN<Scalar, N> before = torques_;
    torques_ = saturated(drives_, torques);
    if (!safe_) return;
    safe_ = false;
    ++returns_;
    const std::uint32_t length = tick_ - episode_start_;
    if (length > longest_episode_ms_) longest_episode_ms_ = length;
    const Scalar jump = (torques_ - before).cwiseAbs().maxCoeff();
    if (jump > largest_return_jump_) largest_return_jump_ = jump;
    // (at rest, with no energy to lose, the ratio says nothing)
    if (entry_energy_ > Scalar(1e-9)) {
      const Scalar ratio = plant_.kinetic_energy() / entry_energy_;
      if (ratio > largest_energy_ratio_) largest_energy_ratio_ = ratio;
    }
  }

  void note_limits() noexcept {
    const VectorN<Scalar, N>& q = plant_.state().joint_positions;
    for (int i = 0; i < N; ++i) {
      const Scalar below = q(i) - lower_(i), above = upper_(i) - q(i);
      const Scalar margin = below < above ? below : above;
      if (!(margin >= closest_to_limit_)) {  // (a NaN counts as past the limit)
        closest_to_limit_ = margin;
        closest_joint_ = i;
      }
    }
  }

  ArmPlant<Scalar, N> plant_;
  Drives<Scalar, N> drives_;
  VectorN<Scalar, N> lower_ = VectorN<Scalar, N>::Constant(-std::numeric_limits<Scalar>::infinity());
  VectorN<Scalar, N> upper_ = VectorN<Scalar, N>::Constant(std::numeric_limits<Scalar>::infinity());
  VectorN<Scalar, N> torques_ = VectorN<Scalar, N>::Zero();
  std::uint32_t tick_ = 0;
  std::uint32_t due_ = control_period_ms;  // the first command is due at tick 10
  std::uint32_t safe_ms_ = 0, safe_episodes_ = 0, returns_ = 0, longest_episode_ms_ = 0, episode_start_ = 0;
  std::uint32_t missed_commands_ = 0, refused_commands_ = 0, unread_commands_ = 0, catch_ups_ = 0;
  Scalar entry_energy_ = Scalar(0), largest_return_jump_ = Scalar(0), largest_energy_ratio_ = Scalar(0);
  Scalar closest_to_limit_ = std::numeric_limits<Scalar>::infinity();
  int closest_joint_ = 0;
  bool safe_ = false;
};

/// What a control job found.
enum class ControlResult : std::uint8_t {
  ok,            ///< torques computed from a sample of its release
  stale_sample,  ///< the newest sample is older than max_sample_age_ms, or could not be read
  failed,        ///< the rate or torque solve failed (singular, or a non-finite sample)
};

/// The controller task's job: compute() from the newest sample, then hand_over() the command
/// (on time and computed) or the safe command. After a safe command, or when the sample says
/// that the drives hold their safe command, the next computed job restarts the controller from
/// the measured state and the drives' safe command (ArmController::restart), and its command
/// ends the drives' safe episode: a return, counted by recoveries().
template <class Scalar, int N>
class ControllerJob {
 public:
  /// `drives`: those of the plant, whose safe command a return takes over from.
  ControllerJob(const LoopSetup<Scalar, N>& setup, const Drives<Scalar, N>& drives)
      : controller_(setup), drives_(drives) {}

  /// The torques for the job released at tick `release`, due at release + control_period_ms,
  /// from the newest sample. `sensed` is the samples' mailbox, or any type with its read().
  template <class Samples>
  ControlResult compute(const Samples& sensed, std::uint32_t release) noexcept {
    restarted_ = false;
    if (!sensed.read(sample_)) {
      ++unread_samples_;
      return ControlResult::stale_sample;
    }
    const auto age = static_cast<std::int32_t>(release - sample_.tick);  // < 0: newer than the release
    if (age > static_cast<std::int32_t>(max_sample_age_ms)) return ControlResult::stale_sample;
    controller_.sense(sample_.state);
    // The reference is timed by the sample's tick: the time of the state it is compared with.
    const Scalar t = Scalar(sample_.tick) / Scalar(1000);
    // The drives hold their safe command after this controller's safe command, and also after
    // a command of it that did not reach them in time (only the sample says so): this command
    // takes over from it.
    restarted_ = restart_ || sample_.drives_safe;
    if (restarted_) {
      if (!controller_.restart(t, safe_torques(drives_, sample_.state.joint_rates))) return ControlResult::failed;
      last_tick_ = sample_.tick;
    }
    const Scalar dt = Scalar(sample_.tick - last_tick_) / Scalar(1000);
    if (!controller_.control(t, dt)) return ControlResult::failed;
    last_tick_ = sample_.tick;
    command_.apply_at = release + control_period_ms;
    command_.torques = controller_.torques();
    command_.safe = false;
    command_.resumes = restarted_;
    return ControlResult::ok;
  }

  /// Publishes compute()'s command when it is computed and on time (the caller checks the
  /// deadline and publishes in one critical section), the safe command otherwise. Returns true
  /// when the command was handed over.
  template <class Commands>
  bool hand_over(ControlResult result, bool on_time, Commands& commanded) noexcept {
    if (on_time && result == ControlResult::ok) {
      commanded.publish(command_);
      restart_ = false;
      if (restarted_) {
        ++recoveries_;
        restarted_ = false;
        const Scalar window = controller_.rejoin_end() - Scalar(sample_.tick) / Scalar(1000);
        if (window > longest_rejoin_) longest_rejoin_ = window;
      }
      if (recoveries_ > 0 && Scalar(sample_.tick) / Scalar(1000) >= controller_.rejoin_end()) {
        const Scalar e = controller_.path_error();
        if (e > settled_error_) settled_error_ = e;
      }
      return true;
    }
    commanded.publish(safe_command());
    ++safe_commands_;
    if (!on_time) ++late_jobs_;
    if (result == ControlResult::stale_sample) ++stale_samples_;
    if (result == ControlResult::failed) ++failed_steps_;
    restart_ = true;
    return false;
  }

  const Command<Scalar, N>& command() const noexcept { return command_; }

  /// The safe command: the drives apply their SafePolicy from the plant job that reads it.
  static Command<Scalar, N> safe_command() noexcept {
    Command<Scalar, N> c;
    c.safe = true;
    return c;
  }

  std::uint32_t safe_commands() const noexcept { return safe_commands_; }
  std::uint32_t late_jobs() const noexcept { return late_jobs_; }
  std::uint32_t stale_samples() const noexcept { return stale_samples_; }
  /// Of the stale samples, those whose read failed.
  std::uint32_t unread_samples() const noexcept { return unread_samples_; }
  std::uint32_t failed_steps() const noexcept { return failed_steps_; }
  std::uint32_t recoveries() const noexcept { return recoveries_; }
  /// The largest path error of the handed-over jobs after a return's rejoining window (from
  /// the first return on; m), and the longest rejoining window (s).
  Scalar settled_error() const noexcept { return settled_error_; }
  Scalar longest_rejoin() const noexcept { return longest_rejoin_; }

  ArmController<Scalar, N>& controller() noexcept { return controller_; }

 private:
  ArmController<Scalar, N> controller_;
  Drives<Scalar, N> drives_;
  Sample<Scalar, N> sample_{};
  Command<Scalar, N> command_{};
  std::uint32_t last_tick_ = 0;
  std::uint32_t safe_commands_ = 0, late_jobs_ = 0, stale_samples_ = 0, unread_samples_ = 0, failed_steps_ = 0;
  std::uint32_t recoveries_ = 0;
  Scalar settled_error_ = Scalar(0), longest_rejoin_ = Scalar(0);
  bool restart_ = false;    // a safe command was published: the next command restarts
  bool restarted_ = false;  // compute() restarted the controller
};

}  // namespace spart::embedded
