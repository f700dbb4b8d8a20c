// STM32F405 board image: 1 kHz SysTick runs the inner wheel-speed loop; every control period
// the main loop runs the application tick and sends its actuator frame as telemetry on USART1
// (which also accepts a new config while not tracking). The seam tracker talks on USART2.
#include "wmm/core/controller.hpp"
#include "wmm/core/paper_config.hpp"
#include "wmm/fw/build_id.hpp"
#include "wmm/fw/control_app.hpp"
#include "wmm/fw/operator.hpp"
#include "wmm/fw/reports.hpp"
#include "wmm/fw/schedule.hpp"
#include "wmm/fw/tick_monitor.hpp"
#include "wmm/fw/wheel_drive.hpp"
#include "wmm/hal/link/host_link.hpp"
#include "wmm/hal/link/seam_link.hpp"
#include "wmm/hal/stm32/clock.hpp"
#include "wmm/hal/stm32/encoders.hpp"
#include "wmm/hal/stm32/pins.hpp"
#include "wmm/hal/stm32/servos.hpp"
#include "wmm/hal/stm32/timing.hpp"
#include "wmm/hal/stm32/usart.hpp"
#include "wmm/wire/log.hpp"
#include "wmm/hal/stm32/wheel_pwm.hpp"
#ifdef WMM_BOARD_STUB_SENSORS
#include "stub_sensors.hpp"
#endif

extern "C" std::uint32_t wmm_rt_stack_used();

namespace {

using namespace wmm;
namespace st = hal::stm32;

constexpr std::uint32_t kInnerHz = fw::kBoardSchedulerHz;  // wheel-speed loop and scheduler resolution
constexpr std::uint32_t kWatchdogMs = fw::kBoardWatchdogMs;

// The sensor and actuator backends: the board's registers, or (wmm_board_stub, for QEMU)
// deterministic stand-ins that take the same constructor arguments (stub_sensors.hpp).
#ifdef WMM_BOARD_STUB_SENSORS
using SeamBackend = board::StubSeam;
using JointBackend = board::StubJoints;
using EncoderBackend = board::StubEncoders;
using PwmBackend = board::StubPwm;
#else
using SeamBackend = hal::LinkSeamSensor<st::Usart<>>;
using JointBackend = st::PwmServos<>;
using EncoderBackend = st::QuadratureEncoders<>;
using PwmBackend = st::HBridgePwm<>;
#endif
using Wheels = fw::ClosedLoopWheels<EncoderBackend, PwmBackend>;


struct BoardHal {
  SeamBackend seam;
  JointBackend joints;
  Wheels wheels;
  st::GpioOutput<> torch;
};

// Shared with SysTick_Handler (set by main before the interrupt is enabled): the ISR reaches the
// inner loop and the tick only through these.
// NOLINTBEGIN(cppcoreguidelines-avoid-non-const-global-variables)
st::ClockResult g_clock;
st::SysTickTimer<>* g_tick = nullptr;
Wheels* g_wheels = nullptr;
// NOLINTEND(cppcoreguidelines-avoid-non-const-global-variables)

}  // namespace

extern "C" void SysTick_Handler() {
  if (g_wheels != nullptr) g_wheels->inner_step();
  if (g_tick != nullptr) g_tick->on_interrupt();
}

int main() {
  g_clock = st::clock_setup(st::block<st::RccRegs>(st::addr::kRcc), st::block<st::FlashRegs>(st::addr::kFlash));
  st::enable_peripheral_clocks(st::block<st::RccRegs>(st::addr::kRcc));
  // Every pin of the board (st::kBoardPins): port clocks, AF/analog/output modes.
  st::configure_pins(st::block<st::RccRegs>(st::addr::kRcc),
                     {&st::block<st::GpioRegs>(st::addr::kGpioA), &st::block<st::GpioRegs>(st::addr::kGpioB),
                      &st::block<st::GpioRegs>(st::addr::kGpioC), &st::block<st::GpioRegs>(st::addr::kGpioD),
                      &st::block<st::GpioRegs>(st::addr::kGpioE)},
                     st::kBoardPins);

  static st::Usart<> host_uart(st::block<st::UsartRegs>(st::addr::kUsart1));
  static st::Usart<> seam_uart(st::block<st::UsartRegs>(st::addr::kUsart2));
  host_uart.start(g_clock.apb2_hz, 921'600u);
  seam_uart.start(g_clock.apb1_hz, 460'800u);

  static EncoderBackend encoders(st::block<st::TimRegs>(st::addr::kTim3), st::block<st::TimRegs>(st::addr::kTim4));
  static PwmBackend pwm(st::block<st::TimRegs>(st::addr::kTim1), g_clock.apb2_timer_hz, 20'000u);
  encoders.start();
  pwm.start();
  const std::array<st::ServoCalibration, 3> cal{};
  static BoardHal board{
      SeamBackend(seam_uart, 3),
      JointBackend(st::block<st::TimRegs>(st::addr::kTim5), st::block<st::AdcRegs>(st::addr::kAdc1),
                   g_clock.apb1_timer_hz, cal),
      Wheels(encoders, pwm, fw::WheelPiConfig{}),
      st::GpioOutput<>(st::block<st::GpioRegs>(st::addr::kGpioB), st::pin_of(st::PinRole::torch).pin)};
  board.torch.start();
  board.joints.start();

  st::DwtCycleCounter<> cycles(st::block<st::DwtRegs>(st::addr::kDwt),
                               st::block<st::Reg>(st::addr::kDemcr));
  cycles.start();
  static hal::HostLink<st::Usart<>> link(host_uart);
  // Until the host sends another config: the paper's robot with the wheel law that converges
  // and the board's own limits (robots/paper.json); the operator starts the weld.
  wire::BoardConfig config{core::paper_config(core::WheelLaw::pe), wire::BoardLimits{}};
  static fw::ControlApp<BoardHal> app(board, fw::supervisor_limits(config.limits));
  app.configure(config.core);
  app.set_limits(config.limits);
  board.wheels.set_encoder_checks(fw::encoder_checks(config.limits));

  fw::PeriodicSchedule schedule({kInnerHz, g_clock.sysclk_hz, kWatchdogMs});
  (void)schedule.set_period(config.core.period);  // 10 ms: whole ms, covered by the watchdog
  fw::TickMonitor& monitor = schedule.monitor();

  static st::SysTickTimer<> tick(st::block<st::SysTickRegs>(st::addr::kSysTick), g_clock.sysclk_hz);
  g_tick = &tick;
  g_wheels = &board.wheels;
  tick.start(kInnerHz);
  st::IndependentWatchdog<> watchdog(st::block<st::IwdgRegs>(st::addr::kIwdg));
  watchdog.start(kWatchdogMs);
  link.send(wire::Hello{fw::build_id(), 1, static_cast<std::uint8_t>(app.supervisor().state())});
  // Flight recorder (docs/telemetry.md): a log header now and after every accepted config, a
  // log record every tick; a capture of USART1 is a log file for wmm-replay.
  const auto send_log_header = [&](const core::Config& c) {
    wire::LogHeader h;
    h.build_id = fw::build_id();
    h.source = wire::LogSource::board;
    h.config = c;
    link.send(h);
  };
  send_log_header(config.core);

  std::uint32_t ticks = 0;
  fw::OperatorRequests operator_requests;  // start/stop/clear from USART1 (wire::OperatorCommand)
  fw::EventReports events;
  for (;;) {
    switch (link.poll()) {
      case hal::LinkEvent::config: {
        if (app.supervisor().state() == fw::State::tracking) break;  // never swap the law mid-weld
        wire::ErrorReport refusal = fw::config_refusal(link.config());
        if (refusal.code == wire::ErrorCode::none) {
          const core::ConfigError err = schedule.set_period(link.config().core.period);
          if (err != core::ConfigError::kOk) refusal = {wire::ErrorCode::bad_config, 0, 0, static_cast<std::uint32_t>(err)};
        }
        if (refusal.code != wire::ErrorCode::none) {  // telemetry only: the board keeps its config
          link.send(refusal);
          break;
        }
        config = link.config();
        app.configure(config.core);
        app.set_limits(config.limits);
        board.wheels.set_encoder_checks(fw::encoder_checks(config.limits));
        send_log_header(config.core);
        operator_requests.on_start();  // a config from the operator's station means "weld with this"
        break;
      }
      case hal::LinkEvent::command: operator_requests.on_command(link.command().code); break;
      case hal::LinkEvent::sensor:  // the host link carries no sensors on the board
      case hal::LinkEvent::none: break;
    }
    if (!schedule.due(tick.take())) continue;
    monitor.tick_started(cycles.now());
    fw::TickStatus status;
    operator_requests.apply(status);
    status.overrun_fault = monitor.fault();
    status.link_fault = false;  // telemetry loss must not stop a weld; it is counted instead
    const wire::ActuatorFrame& f = app.tick(ticks, status, 0u);
    operator_requests.after_tick(app.supervisor().state());
    monitor.tick_finished(cycles.now());
    // After tick_finished: kFwOverrun covers a late start and a long tick of this same tick.
    if (monitor.overrun_last_tick()) app.add_fw_flags(wire::kFwOverrun);
    events.after_tick(monitor, app.supervisor(), [&](const wire::ErrorReport& e) { link.send(e); });
    link.send(f);
    link.send(wire::make_log_record(ticks, app.last_inputs(), board.wheels.counts(), app.last_sensor_valid(),
                                    app.last_outputs(), app.last_stepped(), f.state, f.fw_flags));
    if (++ticks % 100u == 0u) {
      const wire::SequenceCheck& sq = board.seam.sequence();
      link.send(wire::Status{ticks, wmm_rt_stack_used(), monitor.worst_duration(), monitor.overruns(),
                             link.errors().total(), g_clock.sysclk_hz, board.seam.errors().total() + sq.gaps(),
                             host_uart.overruns() + seam_uart.overruns()});
    }
    watchdog.kick();
  }
}
