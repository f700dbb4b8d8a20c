// STM32F405 board image: 1 kHz SysTick runs the inner wheel-speed loop; every control period
// the main loop runs the application tick and sends its actuator frame as telemetry on USART1
// (which also accepts a new config while not tracking). The seam tracker talks on USART2.
#include "wmm/core/controller.hpp"
#include "wmm/core/paper_config.hpp"
#include "wmm/fw/board_pacing.hpp"
#include "wmm/fw/main_loop.hpp"
#include "wmm/fw/schedule.hpp"
#include "wmm/fw/wheel_drive.hpp"
#include "wmm/hal/link/host_link.hpp"
#include "wmm/hal/link/seam_link.hpp"
#include "wmm/hal/stm32/clock.hpp"
#include "wmm/hal/stm32/encoders.hpp"
#include "wmm/hal/stm32/pins.hpp"
#include "wmm/hal/stm32/servos.hpp"
#include "wmm/hal/stm32/timing.hpp"
#include "wmm/hal/stm32/usart.hpp"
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
  st::Usart<>* host_uart = nullptr;
  st::Usart<>* seam_uart = nullptr;
  // What the Status frame reports of the board.
  [[nodiscard]] std::uint32_t seam_link_errors() const { return seam.errors().total() + seam.sequence().gaps(); }
  [[nodiscard]] std::uint32_t uart_overruns() const { return host_uart->overruns() + seam_uart->overruns(); }
  [[nodiscard]] static std::uint32_t stack_used() { return wmm_rt_stack_used(); }
};

using Pacing = fw::BoardPacing<st::SysTickTimer<>, st::IndependentWatchdog<>>;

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
      st::GpioOutput<>(st::block<st::GpioRegs>(st::addr::kGpioB), st::pin_of(st::PinRole::torch).pin),
      &host_uart, &seam_uart};
  board.torch.start();
  board.joints.start();

  static st::DwtCycleCounter<> cycles(st::block<st::DwtRegs>(st::addr::kDwt), st::block<st::Reg>(st::addr::kDemcr));
  cycles.start();
  static hal::HostLink<st::Usart<>> link(host_uart);
  static fw::PeriodicSchedule schedule({kInnerHz, g_clock.sysclk_hz, kWatchdogMs});
  static st::SysTickTimer<> tick(st::block<st::SysTickRegs>(st::addr::kSysTick), g_clock.sysclk_hz);
  static st::IndependentWatchdog<> watchdog(st::block<st::IwdgRegs>(st::addr::kIwdg));
  static Pacing pacing(schedule, tick, watchdog);
  // Flight recorder (docs/telemetry.md): a log header at boot and after every accepted config,
  // a log record every tick; a capture of USART1 is a log file for wmm-replay.
  static fw::MainLoop<BoardHal, st::Usart<>, st::DwtCycleCounter<>, Pacing> loop(
      board, link, cycles, pacing, fw::LoopOptions{g_clock.sysclk_hz, 100, true, wire::LogSource::board});

  g_tick = &tick;
  g_wheels = &board.wheels;
  tick.start(kInnerHz);
  watchdog.start(kWatchdogMs);
  // Until the host sends another config: the paper's robot with the wheel law that converges
  // and the board's own limits (robots/paper.json); the operator starts the weld. 10 ms: whole
  // ms, covered by the watchdog.
  (void)loop.boot_with(wire::BoardConfig{core::paper_config(core::WheelLaw::pe), wire::BoardLimits{}});
  for (;;) loop.run_once();
}
