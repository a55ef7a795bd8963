// The control loop of the FreeRTOS images as two jobs that exchange data the way tasks of a
// flight computer do, with no RTOS in this file: the host runs the jobs one after the other in
// the order of the schedule (reference.cpp), the images run them as tasks (main.cpp).
//
// Timing (logical execution time): the plant job of tick m integrates the millisecond before m
// with the torques held and publishes the state x(m) as sample m. The controller's job released
// at tick 10k reads sample 10k and publishes its torques tagged "apply at step 10k + 10", its
// deadline; the plant applies a command at the step of its tag. So the torques
// applied never depend on how long a control job took, only on whether it met its deadline:
// the images and the host give the same numbers.
#pragma once

#include "control_loop.hpp"

#include <atomic>
#include <cstdint>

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

/// The sensed state, as the plant publishes it each millisecond.
template <class Scalar, int N>
struct Sample {
  std::uint32_t step = 0;  ///< plant steps so far (ms since the start)
  FloatingBaseState<Scalar, N> state{};
};

/// Joint torques, as the controller publishes them.
template <class Scalar, int N>
struct Command {
  std::uint32_t apply_at = 0;  ///< the plant step at which they apply (the control job's deadline)
  VectorN<Scalar, N> torques = VectorN<Scalar, N>::Zero();
  bool safe = false;  ///< the safe command (zero torque) after an overrun or a failed step
};

inline constexpr std::uint32_t plant_period_ms = 1;
inline constexpr std::uint32_t control_period_ms = 10;
/// The images run 10 simulated seconds.
inline constexpr std::uint32_t run_ms = 10000;

/// The plant task's job: the simulated arm standing in for the hardware (sensors and drives).
template <class Scalar, int N>
class PlantJob {
 public:
  explicit PlantJob(const LoopSetup<Scalar, N>& setup) : plant_(setup) {}

  /// Publishes sample 0 (before the tasks start).
  void start(Mailbox<Sample<Scalar, N>>& sensed) noexcept { sensed.publish({0, plant_.state()}); }

  /// One release: the last millisecond with the torques held, the new sample, then the command
  /// due. A drive holds its last set-point until a newer one is due; at a step where the
  /// controller's command is due but has not arrived (its deadline missed) the drives go to
  /// zero torque until the next command arrives in time. False when the step failed.
  bool run(Mailbox<Sample<Scalar, N>>& sensed, const Mailbox<Command<Scalar, N>>& commanded) noexcept {
    if (safe_) ++safe_steps_;
    const bool ok = plant_.step(Scalar(plant_period_ms) / Scalar(1000), torques_);
    ++step_;
    sensed.publish({step_, plant_.state()});
    Command<Scalar, N> c;
    // The plant preempts the controller, so its read never sees the slot being written.
    const bool read = commanded.read(c);
    if (read && c.safe) {
      hold_safe();
    } else if (read && c.apply_at == step_) {
      torques_ = c.torques;
      applied_at_ = step_;
      safe_ = false;
    }
    if (step_ == next_due_) {
      if (applied_at_ != step_) {
        ++missed_commands_;
        hold_safe();
      }
      next_due_ += control_period_ms / plant_period_ms;
    }
    return ok;
  }

  std::uint32_t step() const noexcept { return step_; }
  /// Steps integrated with the safe command (zero torque), and how many times it began.
  std::uint32_t safe_steps() const noexcept { return safe_steps_; }
  std::uint32_t safe_episodes() const noexcept { return safe_episodes_; }
  /// Steps at which the controller's command was due and had not arrived.
  std::uint32_t missed_commands() const noexcept { return missed_commands_; }
  const FloatingBaseState<Scalar, N>& state() const noexcept { return plant_.state(); }

 private:
  void hold_safe() noexcept {
    if (!safe_) ++safe_episodes_;
    safe_ = true;
    torques_.setZero();
  }

  ArmPlant<Scalar, N> plant_;
  VectorN<Scalar, N> torques_ = VectorN<Scalar, N>::Zero();
  std::uint32_t step_ = 0;
  std::uint32_t next_due_ = control_period_ms / plant_period_ms;  // the first command is due at step 10
  std::uint32_t applied_at_ = 0;
  std::uint32_t safe_steps_ = 0;
  std::uint32_t safe_episodes_ = 0;
  std::uint32_t missed_commands_ = 0;
  bool safe_ = false;
};

/// What a control job found.
enum class ControlResult : std::uint8_t {
  ok,           ///< torques computed from the sample of its release
  stale_sample, ///< the sample is not that of its release (the plant is behind) or could not be read
  failed,       ///< the rate or torque solve failed (singular, or non-finite input)
};

/// The controller task's job: compute() from the sample of its release, then the task hands
/// over command() (on time) or safe_command() (after an overrun or a failed step).
template <class Scalar, int N>
class ControllerJob {
 public:
  explicit ControllerJob(const LoopSetup<Scalar, N>& setup) : controller_(setup) {}

  ControlResult compute(const Mailbox<Sample<Scalar, N>>& sensed, std::uint32_t release) noexcept {
    if (!sensed.read(sample_) || sample_.step != release) return ControlResult::stale_sample;
    controller_.sense(sample_.state);
    const Scalar t = Scalar(sample_.step) / Scalar(1000);
    const Scalar dt = Scalar(sample_.step - last_step_) / Scalar(1000);
    last_step_ = sample_.step;
    if (!controller_.control(t, dt)) return ControlResult::failed;
    command_.apply_at = release + control_period_ms;
    command_.torques = controller_.torques();
    command_.safe = false;
    return ControlResult::ok;
  }

  const Command<Scalar, N>& command() const noexcept { return command_; }

  /// Zero joint torque, from the plant's next step: on a free-floating base the arm then coasts
  /// and puts no reaction on the base (the momentum stays what it was).
  static Command<Scalar, N> safe_command() noexcept {
    Command<Scalar, N> c;
    c.safe = true;
    return c;
  }

  ArmController<Scalar, N>& controller() noexcept { return controller_; }

 private:
  ArmController<Scalar, N> controller_;
  Sample<Scalar, N> sample_{};
  Command<Scalar, N> command_{};
  std::uint32_t last_step_ = 0;
};

}  // namespace spart::embedded
