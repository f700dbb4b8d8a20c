// Lint-only TU (never linked): the wire, hal and firmware headers are header-only templates used by
// the images (ARM) and by the tests (not linted), so clang-tidy and cppcheck see them here,
// instantiated with the backends the board and QEMU images use. tools/lint fails if a header
// under wire/include, hal/include, firmware/include or firmware/wheel_loop/include is missing
// from this list.
#include "wmm/fw/board_limits.hpp"
#include "wmm/fw/board_pacing.hpp"
#include "wmm/fw/build_id.hpp"
#include "wmm/fw/control_app.hpp"
#include "wmm/fw/input_checks.hpp"
#include "wmm/fw/link_watch.hpp"
#include "wmm/fw/lockstep_node.hpp"
#include "wmm/fw/main_loop.hpp"
#include "wmm/fw/operator.hpp"
#include "wmm/fw/reports.hpp"
#include "wmm/fw/schedule.hpp"
#include "wmm/fw/supervisor.hpp"
#include "wmm/fw/tick_monitor.hpp"
#include "wmm/fw/wheel_drive.hpp"
#include "wmm/fw/wheel_pi.hpp"
#include "wmm/hal/link/host_link.hpp"
#include "wmm/hal/link/seam_link.hpp"
#include "wmm/hal/roles.hpp"
#include "wmm/hal/stm32/clock.hpp"
#include "wmm/hal/stm32/encoders.hpp"
#include "wmm/hal/stm32/pins.hpp"
#include "wmm/hal/stm32/regs.hpp"
#include "wmm/hal/stm32/servos.hpp"
#include "wmm/hal/stm32/timer_bits.hpp"
#include "wmm/hal/stm32/timing.hpp"
#include "wmm/hal/stm32/usart.hpp"
#include "wmm/hal/stm32/wheel_pwm.hpp"
#include "wmm/wire/board_limits.hpp"
#include "wmm/wire/bytes.hpp"
#include "wmm/wire/cobs.hpp"
#include "wmm/wire/crc16.hpp"
#include "wmm/wire/frame.hpp"
#include "wmm/wire/log.hpp"
#include "wmm/wire/messages.hpp"

namespace st = wmm::hal::stm32;
namespace hal = wmm::hal;
namespace fw = wmm::fw;

// The board's backends (firmware/board/main.cpp) and the QEMU image's (firmware/qemu/main.cpp).
template class st::QuadratureEncoders<>;
template class st::HBridgePwm<>;
template class st::PwmServos<>;
template class st::Usart<>;
template class st::SysTickTimer<>;
template class st::IndependentWatchdog<>;
template class st::DwtCycleCounter<>;
template class st::TimerCycleCounter<>;
template class st::GpioOutput<>;
template st::ClockResult st::clock_setup<st::Mmio>(st::RccRegs&, st::FlashRegs&, std::uint32_t);
template void st::enable_peripheral_clocks<st::Mmio>(st::RccRegs&);
template void st::configure_pins<st::Mmio, st::kBoardPins.size()>(st::RccRegs&, const std::array<st::GpioRegs*, 5>&,
                                           const decltype(st::kBoardPins)&);
template class hal::LinkSeamSensor<st::Usart<>>;
template class hal::HostLink<st::Usart<>>;
template class fw::ClosedLoopWheels<st::QuadratureEncoders<>, st::HBridgePwm<>>;
template class fw::ControlApp<hal::FrameHal>;
template class fw::LockstepNode<st::Usart<>, st::TimerCycleCounter<>, fw::QemuRoles<st::Usart<>, std::uint32_t (*)()>>;
