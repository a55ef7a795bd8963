// The NPS arm's controller as FreeRTOS tasks (Cortex-M7 in double, Cortex-M4F in float), with
// the simulated arm as the task that stands in for the hardware:
//   plant      1 kHz, highest priority: one RK4 step of the O(n) forward dynamics per tick,
//              publishes the sensed state, applies the torques due (flight_loop.hpp);
//   controller 100 Hz: kinematics, floating-base Jacobian, resolved motion-rate and computed
//              torque from the sample of its release, torques due at its deadline;
//   monitor    lowest: a telemetry line every simulated second, the checks at the end.
// Every task, stack and kernel object is static; the image links no heap. Each job is paced by
// xTaskDelayUntil and timed in CPU time (the board's 25 MHz timer read at every context
// switch). A job that ends after its next release is a deadline miss; what follows one is in
// docs/embedded.md ("Running under FreeRTOS", "Deadlines, overruns and faults"). After run_ms
// the monitor compares the outcome with the host's (expected_rtos.hpp), prints the report and
// ends the run:
//   0 every deadline met, outcome as on the host, no joint past a limit, every stack margin
//     >= 25 %, a 1 ms tick
//   1 a check failed
//   2 deadline misses, after which the drives held the safe command and the loop returned to
//     control within the bounds of flight_loop.hpp (after plant overruns within 3 periods)
//   3 fault (startup.cpp)   4 failed configASSERT   5 stack overflow
#include "expected_rtos.hpp"
#include "board.hpp"
#include "flight_loop.hpp"
#include "semihosting.hpp"

#include <FreeRTOS.h>
#include <task.h>

#include <atomic>
#include <cstdint>
#include <new>

#ifdef SPART_EMBEDDED_FLOAT
using Scalar = float;
// The host's float schedule differs from its double one by host_float_error (8e-5 over the
// 10 s); the target's float rounds differently (fused multiply-adds): 10x that, rounded up.
constexpr double tolerance = 1e-3;
static_assert(10 * spart::embedded::host_float_error <= tolerance, "the float tolerance no longer allows 10x the host's");
#else
using Scalar = double;
// Same IEEE double arithmetic as the host; only contraction to fused multiply-adds and libm's
// last bits differ, over 10,000 RK4 steps of a stable closed loop. 1e-12 still catches any
// real difference, such as a torque applied one step early or late.
constexpr double tolerance = 1e-12;
#endif

namespace {

using namespace spart::embedded;
constexpr int joints = 4;
using Plant = PlantJob<Scalar, joints>;
using Controller = ControllerJob<Scalar, joints>;

// ---- time: the board's CMSDK APB timer 0, a 32-bit down-counter at 25 MHz (40 ns) ----------
constexpr std::uint32_t timer_hz = 25000000u;
constexpr std::uint32_t timer_ctrl = 0x40000000u, timer_value = 0x40000004u, timer_reload = 0x40000008u;
void start_timer() {
  reg(timer_ctrl) = 0;
  reg(timer_reload) = 0xFFFFFFFFu;
  reg(timer_value) = 0xFFFFFFFFu;
  reg(timer_ctrl) = 1u;  // enable, no interrupt
}
inline std::uint32_t now() { return 0xFFFFFFFFu - reg(timer_value); }  // counts since start_timer

// ---- CPU time per task, kept by the kernel's trace hooks (FreeRTOSConfig.h) ------------------
enum TaskIndex { plant_task, controller_task, monitor_task, task_count, idle_task = task_count };
const char* const task_names[task_count] = {"plant", "controller", "monitor"};
TaskHandle_t handles[task_count + 1] = {};
struct CpuClock {
  std::uint64_t busy = 0;   // timer counts spent running
  std::uint32_t since = 0;  // switched in at
};
CpuClock clocks[task_count + 1];

int index_of(const void* task) {
  for (int i = 0; i <= task_count; ++i)
    if (handles[i] == task) return i;
  return -1;
}

/// CPU time of the calling task so far, in timer counts.
std::uint64_t cpu_time(TaskIndex self) {
  taskENTER_CRITICAL();
  const std::uint64_t t = clocks[self].busy + (now() - clocks[self].since);
  taskEXIT_CRITICAL();
  return t;
}

/// Per task: releases, misses and the CPU time of its jobs.
struct JobStats {
  std::atomic<std::uint32_t> releases{0};
  std::atomic<std::uint32_t> misses{0};   // jobs that ended after their next release
  std::atomic<std::uint32_t> skipped{0};  // releases not run because of a miss
  std::uint32_t worst = 0;                // timer counts
  std::uint64_t total = 0;
  void add(std::uint64_t counts) {
    const auto c = static_cast<std::uint32_t>(counts);
    if (c > worst) worst = c;
    total += c;
  }
};
JobStats stats[task_count];
std::atomic<bool> plant_done{false}, controller_done{false};
bool plant_ok = true;
// The last burst of plant overruns (consecutive jobs that ended late): the release of its first
// job and the end of its last (ticks), and the longest time from such an end to the return of
// a safe episode that began in the burst or within a control period after it (ms). Written by
// the plant task only.
std::uint32_t overrun_release = 0, overrun_end = 0, plant_returns = 0, longest_return_ms = 0;
bool plant_overran = false, in_burst = false;

// ---- the jobs and what they exchange, in static storage ---------------------------------------
alignas(Plant) unsigned char plant_storage[sizeof(Plant)];
alignas(Controller) unsigned char controller_storage[sizeof(Controller)];
alignas(Mailbox<Sample<Scalar, joints>>) unsigned char sensed_storage[sizeof(Mailbox<Sample<Scalar, joints>>)];
alignas(Mailbox<Command<Scalar, joints>>) unsigned char commanded_storage[sizeof(Mailbox<Command<Scalar, joints>>)];
Plant* plant = nullptr;
Controller* controller = nullptr;
Mailbox<Sample<Scalar, joints>>* sensed = nullptr;
Mailbox<Command<Scalar, joints>>* commanded = nullptr;

// Stacks in words (uxTaskGetStackHighWaterMark's unit); sized from the measured high-water
// marks with the margin the test asks for (>= 25 % never touched).
constexpr std::uint32_t stack_words[task_count] = {1024, 1280, 768};
StackType_t plant_stack[stack_words[plant_task]];
StackType_t controller_stack[stack_words[controller_task]];
StackType_t monitor_stack[stack_words[monitor_task]];
StaticTask_t tcbs[task_count];

// ---- tests of the overrun paths: extra work in some jobs ---------------------------------------
// `-semihosting-config ...,arg=spart_freertos,arg=overload=N/K` makes every K-th control job
// (jobs K/2, K/2 + K, ...) run N more instructions, as a heavier control law would: a control
// job that finishes late, the safe command, the skipped releases and the return to control.
// `arg=plant-overload=N/K` does the same to the plant's jobs: a burst of plant overruns (the
// skipped releases and their catch-up, stale samples, missing commands) and the return.
// Without the arguments no job carries extra work.
struct Overload {
  std::uint32_t instructions = 0;
  std::uint32_t every = 0;
  bool due(std::uint32_t job) const { return every > 0 && job % every == every / 2; }
};
Overload overload, plant_overload;

/// N/K after `key` at the start of an argument of the command line (none when absent or
/// malformed).
Overload parse_overload(const char* line, const char* key) {
  for (const char* p = line; *p; ++p) {
    if (p != line && p[-1] != ' ') continue;  // the arguments are separated by spaces
    const char* k = key;
    const char* q = p;
    while (*k && *q == *k) {
      ++k;
      ++q;
    }
    if (*k) continue;
    Overload o;
    while (*q >= '0' && *q <= '9') o.instructions = 10u * o.instructions + static_cast<std::uint32_t>(*q++ - '0');
    if (*q++ != '/') return Overload{};
    while (*q >= '0' && *q <= '9') o.every = 10u * o.every + static_cast<std::uint32_t>(*q++ - '0');
    return o.instructions > 0 && o.every > 0 ? o : Overload{};
  }
  return Overload{};
}

double instructions_per_count = 0;  // calibrated before the scheduler starts
double mips() { return instructions_per_count * timer_hz / 1e6; }

/// What an overload is at this clock: its time, against the period of the job it burdens.
void announce(const Overload& o, const char* job, std::uint32_t period_ms) {
  if (o.every == 0) return;
  const double ms = o.instructions / (mips() * 1e3);
  Text t;
  (t << "spart-freertos: test of the overrun path: " << o.instructions << " more instructions in every " << o.every
     << "th " << job << " job (" << ms << " ms at " << mips() << " MIPS, "
     << (ms > period_ms ? "longer than" : "within") << " the " << static_cast<unsigned long>(period_ms)
     << " ms period by itself)")
      .print();
}

/// SYS_GET_CMDLINE: the arguments QEMU was given after the image (`arg=` of -semihosting-config).
void read_arguments() {
  static char line[128];
  struct {
    char* buffer;
    int size;
  } block = {line, static_cast<int>(sizeof line)};
  if (semihost(0x15, &block) != 0) return;
  overload = parse_overload(line, "overload=");
  plant_overload = parse_overload(line, "plant-overload=");
  announce(overload, "control", control_period_ms);
  announce(plant_overload, "plant", plant_period_ms);
}

// ---- the tasks --------------------------------------------------------------------------------
void plant_task_main(void*) {
  TickType_t release = xTaskGetTickCount();
  for (;;) {
    xTaskDelayUntil(&release, plant_period_ms);
    const std::uint64_t start = cpu_time(plant_task);
    // The arm up to this release, the milliseconds of any releases skipped before it included.
    plant_ok = plant->run(*sensed, *commanded, release < run_ms ? release : run_ms) && plant_ok;
    const std::uint32_t job = stats[plant_task].releases.load(std::memory_order_relaxed);
    if (plant_overload.due(job)) spin(plant_overload.instructions / 2 + 1);
    stats[plant_task].add(cpu_time(plant_task) - start);
    stats[plant_task].releases.fetch_add(1, std::memory_order_relaxed);
    if (plant->returns() != plant_returns) {  // the drives took the controller's command again
      plant_returns = plant->returns();
      const std::uint32_t began = plant->episode_start();
      if (plant_overran && began - overrun_release <= overrun_end + control_period_ms - overrun_release &&
          release - overrun_end > longest_return_ms)
        longest_return_ms = release - overrun_end;
    }
    const TickType_t end = xTaskGetTickCount();
    // (Tick arithmetic by differences: right across the tick counter's wrap.)
    if (end != release) {  // ended after its next release: skip to the next one still ahead
      stats[plant_task].misses.fetch_add(1, std::memory_order_relaxed);
      stats[plant_task].skipped.fetch_add(end - release, std::memory_order_relaxed);
      if (!in_burst) overrun_release = release;
      plant_overran = in_burst = true;
      overrun_end = end;
      release = end;
    } else {
      in_burst = false;
    }
    if (plant->tick() >= run_ms) {
      plant_done = true;
      vTaskSuspend(nullptr);
    }
  }
}

void controller_task_main(void*) {
  // Releases at the multiples of the period from tick 0, the ticks at which the drives expect
  // the commands (a task started late waits for the next one).
  const TickType_t started = xTaskGetTickCount();
  TickType_t release = (started + control_period_ms - 1) / control_period_ms * control_period_ms;
  if (release != started) vTaskDelay(release - started);
  for (;;) {
    if (release >= run_ms) {
      controller_done = true;
      vTaskSuspend(nullptr);
    }
    const std::uint64_t start = cpu_time(controller_task);
    const ControlResult result = controller->compute(*sensed, release);
    const std::uint32_t job = stats[controller_task].releases.load(std::memory_order_relaxed);
    if (overload.due(job)) spin(overload.instructions / 2 + 1);
    // Hand the torques over only before the deadline: checked and published with the tick
    // masked, so the plant's job at the deadline either sees them or the miss is counted (and
    // otherwise the safe command, in the same critical section).
    taskENTER_CRITICAL();
    const bool on_time = xTaskGetTickCount() - release < control_period_ms;
    controller->hand_over(result, on_time, *commanded);
    taskEXIT_CRITICAL();
    stats[controller_task].add(cpu_time(controller_task) - start);
    stats[controller_task].releases.fetch_add(1, std::memory_order_relaxed);
    if (!on_time) {  // resume at the next release still ahead, with a fresh sample
      const TickType_t end = xTaskGetTickCount();
      const TickType_t next = release + ((end - release) / control_period_ms + 1) * control_period_ms;
      stats[controller_task].misses.fetch_add(1, std::memory_order_relaxed);
      stats[controller_task].skipped.fetch_add((next - release) / control_period_ms - 1, std::memory_order_relaxed);
      release = next - control_period_ms;
    }
    xTaskDelayUntil(&release, control_period_ms);
  }
}

double microseconds(std::uint64_t counts) { return static_cast<double>(counts) * 1e6 / timer_hz; }

/// Instructions of 2n (a subs/bne loop), timed: the emulated (or real) instruction rate.
void calibrate() {
  const std::uint32_t a = now();
  spin(100000);
  const std::uint32_t b = now();
  instructions_per_count = 200000.0 / static_cast<double>(b - a);
}

void telemetry(TickType_t tick) {
  Sample<Scalar, joints> s;
  const bool read = sensed->read(s);
  Text t;
  (t << "t " << static_cast<unsigned long>(tick) << " ms: sample " << static_cast<unsigned long>(s.tick) << (read ? "" : " (unread)")
     << ", q " << s.state.joint_positions(0) << " " << s.state.joint_positions(1) << " " << s.state.joint_positions(2)
     << " " << s.state.joint_positions(3) << ", control jobs " << stats[controller_task].releases.load()
     << ", misses plant " << stats[plant_task].misses.load() << " controller " << stats[controller_task].misses.load())
      .print();
}

int report(std::uint64_t elapsed) {
  Text t;
  const double mips = ::mips();
  const double tick_us = microseconds(elapsed) / static_cast<double>(xTaskGetTickCount());
  (t << "spart-freertos: " << (sizeof(Scalar) == 4 ? "float" : "double") << ", emulated clock " << mips << " MIPS, "
     << static_cast<unsigned long>(run_ms) << " plant steps in " << static_cast<unsigned long>(xTaskGetTickCount())
     << " ticks of " << tick_us << " us (by the timer)").print();
  // The periods are in ticks: a tick that is not 1 ms (a wrong configCPU_CLOCK_HZ, or an
  // emulator whose timers disagree) would make every figure wrong.
  const bool tick_ok = tick_us > 990.0 && tick_us < 1010.0;
  if (!tick_ok) (t << "the tick is not 1 ms by the timer: the periods are wrong").print();
  Sample<Scalar, joints> last;
  const bool read = sensed->read(last);
  auto& c = controller->controller();
  c.sense(last.state);
  const auto got = outcome(last.state, c.end_effector(), c.max_path_error());
  int worst_index = 0;
  const double worst = largest_difference(got, expected, worst_index);
  const bool match = read && last.tick == run_ms && plant_ok && worst <= tolerance;
  (t << "end-effector " << got.values[11] << " " << got.values[12] << " m, max path error " << got.values[14]
     << " m; largest difference from the host (double): " << worst << " (" << outcome_names[worst_index]
     << "), tolerance " << tolerance << (match ? "" : " MISMATCH")).print();

  bool stacks_ok = true;
  for (int i = 0; i < task_count; ++i) {
    const JobStats& j = stats[i];
    const std::uint32_t releases = j.releases.load();
    const double mean = releases ? static_cast<double>(j.total) / releases : 0.0;
    const std::uint32_t free_words = static_cast<std::uint32_t>(uxTaskGetStackHighWaterMark(handles[i]));
    const std::uint32_t margin = 100u * free_words / stack_words[i];
    stacks_ok = stacks_ok && margin >= 25u;
    (t << "task " << task_names[i] << ": jobs " << releases << ", deadline misses " << j.misses.load() << ", skipped "
       << j.skipped.load() << ", job CPU worst " << microseconds(j.worst) << " us ("
       << static_cast<long>(j.worst * instructions_per_count + 0.5) << " instructions), mean " << mean * 1e6 / timer_hz
       << " us, CPU " << 100.0 * static_cast<double>(clocks[i].busy) / static_cast<double>(elapsed) << " %, stack "
       << 4u * (stack_words[i] - free_words) << " of " << 4u * stack_words[i] << " bytes (" << margin << " % free)")
        .print();
  }
  // The time outside every task's code, idle included: the scheduler between the trace hooks
  // of a switch (the SysTick and PendSV time around it is charged to the task interrupted).
  // With it, the demand of one control period at worst (10 plant jobs, a control job): the
  // slowest clock at which every deadline is met.
  std::uint64_t in_tasks = clocks[idle_task].busy;
  for (int i = 0; i < task_count; ++i) in_tasks += clocks[i].busy;
  const double scheduler_share = 1.0 - static_cast<double>(in_tasks) / static_cast<double>(elapsed);
  const double period_demand = (10.0 * stats[plant_task].worst + stats[controller_task].worst) * instructions_per_count +
                               scheduler_share * (mips * 1e4);  // instructions per 10 ms
  (t << "scheduler " << 100.0 * scheduler_share << " % of the CPU; a control period needs "
     << static_cast<long>(period_demand + 0.5) << " instructions at worst: every deadline met from "
     << period_demand / 1e4 << " MIPS").print();
  const Controller& cj = *controller;
  const Plant& p = *plant;
  const double final_error = static_cast<double>(c.path_error_at(static_cast<Scalar>(run_ms) / Scalar(1000)));
  (t << "controller: safe commands " << cj.safe_commands() << " (late jobs " << cj.late_jobs() << ", stale samples "
     << cj.stale_samples() << " of them unread " << cj.unread_samples() << ", failed steps " << cj.failed_steps()
     << "), recovered " << cj.recoveries() << " times; path error after the returns' rejoining (up to "
     << cj.longest_rejoin() << " s) at most " << cj.settled_error() << " m, at the end " << final_error << " m")
      .print();
  (t << "drives (" << (p.drives().policy == SafePolicy::joint_damping ? "joint damping" : "zero torque")
     << "): safe for " << p.safe_ms() << " ms in " << p.safe_episodes() << " episodes, returns " << p.returns()
     << ", longest episode " << p.longest_episode_ms() << " ms; commands missing at their tick " << p.missed_commands()
     << ", refused " << p.refused_commands() << ", unread " << p.unread_commands() << "; plant catch-ups " << p.catch_ups())
      .print();
  (t << "drives: set-point change at a return at most " << p.largest_return_jump()
     << " N m; kinetic energy at an episode's end at most " << p.largest_energy_ratio()
     << " of its start; closest to a joint limit " << p.closest_to_limit() << " rad (joint " << p.closest_joint() + 1 << ")")
      .print();
  if (plant_overran && p.returns() > 0)
    (t << "after plant overruns the drives took the controller's command again at most " << longest_return_ms
       << " ms after the overrun ended").print();
  // The loop returned to control after any trouble: every safe episode ended in a return, the
  // path error after the returns' rejoining and at the end within flight_loop.hpp's bounds, no
  // joint past a limit, and after plant overruns the drives on the controller's command again
  // within 3 control periods.
  const bool returned = p.returns() == p.safe_episodes() && static_cast<double>(cj.settled_error()) <= return_path_error &&
                        final_error <= final_path_error && p.closest_to_limit() > Scalar(0) &&
                        longest_return_ms <= 3 * control_period_ms;
  if (p.safe_episodes() > 0)
    (t << "return to control: " << (returned ? "within" : "NOT within") << " the bounds (path error after the rejoining <= "
       << return_path_error << " m, at the end <= " << final_path_error
       << " m, no joint past a limit, after a plant overrun <= 30 ms)").print();

  const std::uint32_t misses =
      stats[plant_task].misses.load() + stats[controller_task].misses.load() + plant->missed_commands();
  const std::uint32_t controller_trouble =
      stats[controller_task].misses.load() + cj.stale_samples() + cj.failed_steps() + plant->missed_commands();
  // The overrun behaviour took effect: after trouble in the controller (a late job, a stale
  // sample, a failed step, a command missing at its tick) the drives held the safe command for
  // at least one step, and they never did without such trouble. Misses of the plant alone need
  // no safe command: status 2 says the misses were seen and handled as documented.
  const bool safe_applied = (controller_trouble > 0) == (plant->safe_ms() > 0);
  int status = 1;
  const char* verdict = "FAIL";
  if (misses == 0 && cj.safe_commands() == 0 && match && p.closest_to_limit() > Scalar(0) && stacks_ok && tick_ok) {
    status = 0;
    verdict = "PASS";
  } else if (misses > 0 && safe_applied && returned && plant_ok && stacks_ok && tick_ok) {
    status = 2;
    verdict = "DEADLINE-MISSES";
  }
  (t << "spart-freertos: result " << verdict << " (status " << status << ")").print();
  return status;
}

void monitor_task_main(void*) {
  handles[idle_task] = xTaskGetIdleTaskHandle();  // (known once the scheduler runs; idle has not run yet)
  const std::uint32_t started = now();
  TickType_t release = xTaskGetTickCount();
  while (release < run_ms) {
    xTaskDelayUntil(&release, 1000);
    const std::uint64_t start = cpu_time(monitor_task);
    telemetry(release);
    stats[monitor_task].add(cpu_time(monitor_task) - start);
    stats[monitor_task].releases.fetch_add(1, std::memory_order_relaxed);
    if (xTaskGetTickCount() - release >= 1000) stats[monitor_task].misses.fetch_add(1, std::memory_order_relaxed);
  }
  // The plant and the controller stop after run_ms of their own; a plant behind real time
  // (every job overrunning by one tick takes 2 run_ms) is waited for, up to 2 run_ms more.
  for (std::uint32_t i = 0; i < 2 * run_ms / 10 && !(plant_done && controller_done); ++i) vTaskDelay(10);
  const std::uint64_t elapsed = now() - started;
  if (!(plant_done && controller_done)) {
    Text t;
    (t << "spart-freertos: the tasks did not finish within 2 run lengths after the end of the run").print();
    (t << "spart-freertos: result FAIL (status 1)").print();
    spart::embedded::exit(1);
  }
  spart::embedded::exit(report(elapsed));
}

}  // namespace

extern "C" {

void spart_rtos_switched_in(const void* task) {
  const int i = index_of(task);
  if (i >= 0) clocks[i].since = now();
}
void spart_rtos_switched_out(const void* task) {
  const int i = index_of(task);
  if (i >= 0) clocks[i].busy += now() - clocks[i].since;
}

void spart_rtos_assert_failed(const char* file, int line) {
  Text t;
  (t << "spart-freertos: configASSERT failed at " << file << ":" << line).print();
  spart::embedded::exit(4);
}

void vApplicationStackOverflowHook(TaskHandle_t, char* name) {
  Text t;
  (t << "spart-freertos: stack overflow in task " << name).print();
  spart::embedded::exit(5);
}

int controller_main() {  // the image's entry, called by Reset_Handler (startup.cpp): starts the tasks
  start_timer();
  calibrate();
  read_arguments();
  const auto setup = nps_setup<Scalar>();
  plant = new (plant_storage) Plant(setup, nps_drives<Scalar>());
  controller = new (controller_storage) Controller(setup, nps_drives<Scalar>());
  sensed = new (sensed_storage) Mailbox<Sample<Scalar, joints>>();
  commanded = new (commanded_storage) Mailbox<Command<Scalar, joints>>();
  plant->start(*sensed);
  handles[plant_task] = xTaskCreateStatic(plant_task_main, "plant", stack_words[plant_task], nullptr, 3, plant_stack,
                                          &tcbs[plant_task]);
  handles[controller_task] = xTaskCreateStatic(controller_task_main, "controller", stack_words[controller_task],
                                               nullptr, 2, controller_stack, &tcbs[controller_task]);
  handles[monitor_task] = xTaskCreateStatic(monitor_task_main, "monitor", stack_words[monitor_task], nullptr, 1,
                                            monitor_stack, &tcbs[monitor_task]);
  vTaskStartScheduler();  // does not return
  return 1;
}

}  // extern "C"
