// Board backends on fake register blocks: what they write, in which order, and how they read.
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "recording_bus.hpp"
#include "wmm/hal/stm32/clock.hpp"
#include "wmm/hal/stm32/encoders.hpp"
#include "wmm/hal/stm32/pins.hpp"
#include "wmm/hal/stm32/servos.hpp"
#include "wmm/hal/stm32/timing.hpp"
#include "wmm/hal/stm32/usart.hpp"
#include "wmm/hal/stm32/wheel_pwm.hpp"

namespace st = wmm::hal::stm32;
namespace core = wmm::core;
using wmm::hal::test::offset_in;
using wmm::hal::test::RecordingBus;
using Seq = std::vector<std::pair<std::ptrdiff_t, std::uint32_t>>;

namespace {

template <class Block>
Seq writes_to(const Block& b) {
  Seq s;
  for (const auto& w : RecordingBus::log) {
    const std::ptrdiff_t off = offset_in(b, w.reg);
    if (off >= 0 && off < static_cast<std::ptrdiff_t>(sizeof(Block))) s.emplace_back(off, w.value);
  }
  return s;
}

class Stm32 : public ::testing::Test {
 protected:
  void SetUp() override { RecordingBus::log.clear(); }
};

}  // namespace

TEST_F(Stm32, EncoderStartProgramsEncoderModeThenEnables) {
  st::TimRegs right{}, left{};
  st::QuadratureEncoders<RecordingBus> enc(right, left);
  enc.start();
  // CR1 off, SMCR, CCMR1, CCER, ARR, CNT, CR1 = CEN: counter enabled last.
  const Seq want_right{{0x00, 0}, {0x08, 3}, {0x18, 0x3131}, {0x20, 0}, {0x2C, 0xFFFF}, {0x24, 0}, {0x00, 1}};
  EXPECT_EQ(writes_to(right), want_right);
  const Seq l = writes_to(left);
  ASSERT_EQ(l.size(), 7u);
  EXPECT_EQ(l[3], (std::pair<std::ptrdiff_t, std::uint32_t>{0x20, 1u << 5}));  // left inverted
}

TEST_F(Stm32, EncoderUnwrapsThe16BitCounterBothWays) {
  st::TimRegs right{}, left{};
  st::QuadratureEncoders<RecordingBus> enc(right, left);
  enc.start();
  std::int64_t truth = 0;
  std::uint32_t cnt = 0;
  // Forward in steps of 30000 counts through many wraps, then backward through them again.
  for (int i = 0; i < 20; ++i) {
    truth += 30000;
    cnt = (cnt + 30000u) & 0xFFFFu;
    right.CNT = cnt;
    EXPECT_EQ(enc.read()[0], truth) << i;
  }
  for (int i = 0; i < 40; ++i) {
    truth -= 29999;
    cnt = (cnt - 29999u) & 0xFFFFu;
    right.CNT = cnt;
    EXPECT_EQ(enc.read()[0], truth) << i;
  }
  EXPECT_LT(truth, 0);
  EXPECT_EQ(enc.read()[1], 0);
}

TEST_F(Stm32, EncoderExtendedCountWrapsAt32BitsWithoutUndefinedBehaviour) {
  st::TimRegs right{}, left{};
  st::QuadratureEncoders<RecordingBus> enc(right, left);
  enc.start();
  std::uint32_t cnt = 0;
  std::uint32_t expected = 0;
  for (int i = 0; i < 70000; ++i) {  // 70000 · 32767 > 2^31
    cnt = (cnt + 32767u) & 0xFFFFu;
    expected += 32767u;
    right.CNT = cnt;
    ASSERT_EQ(static_cast<std::uint32_t>(enc.read()[0]), expected) << i;
  }
}

TEST_F(Stm32, HBridgeDutySignBrakeAndCoast) {
  st::TimRegs t{};
  st::HBridgePwm<RecordingBus> pwm(t, 168'000'000u, 20'000u);
  pwm.start();
  EXPECT_EQ(t.ARR, 8399u);
  EXPECT_EQ(t.BDTR, 1u << 15);
  EXPECT_EQ(t.CCER, 0x1111u);
  const Seq start = writes_to(t);
  EXPECT_EQ(start.back(), (std::pair<std::ptrdiff_t, std::uint32_t>{0x00, 0x81}));  // ARPE | CEN last
  RecordingBus::log.clear();
  pwm.set_duty(wmm::hal::kRight, 5000);  // +50 %: IN1 = 4200, IN2 = 0
  pwm.set_duty(wmm::hal::kLeft, -2500);  // −25 %: IN1 = 0, IN2 = 2100
  pwm.set_duty(wmm::hal::kLeft, -20000); // clipped to −100 %
  pwm.brake(wmm::hal::kRight);
  pwm.coast(wmm::hal::kLeft);
  const Seq want{{0x34, 4200}, {0x38, 0},    {0x3C, 0},    {0x40, 2100}, {0x3C, 0},
                 {0x40, 8400}, {0x34, 8400}, {0x38, 8400}, {0x3C, 0},    {0x40, 0}};
  EXPECT_EQ(writes_to(t), want);
}

TEST_F(Stm32, UsartStartsDisabledConfiguresThenEnables) {
  st::UsartRegs u{};
  st::Usart<RecordingBus> usart(u);
  usart.start(84'000'000u, 921'600u);
  const Seq want{{0x0C, 0}, {0x08, 91}, {0x10, 0}, {0x14, 0}, {0x0C, (1u << 13) | (1u << 3) | (1u << 2)}};
  EXPECT_EQ(writes_to(u), want);  // 84 MHz / 921600 = 91.1 → 91
  u.SR = st::usart_bits::kSrTxe;
  const std::uint8_t bytes[] = {0x00, 0x7F, 0xFF};
  RecordingBus::log.clear();
  usart.write(bytes, 3);
  EXPECT_EQ(writes_to(u), (Seq{{0x04, 0x00}, {0x04, 0x7F}, {0x04, 0xFF}}));
  std::uint8_t b = 0;
  EXPECT_FALSE(usart.read(b));
  u.SR = st::usart_bits::kSrRxne | st::usart_bits::kSrOre;
  u.DR = 0x1A5;  // 9th bit must not leak into the byte
  EXPECT_TRUE(usart.read(b));
  EXPECT_EQ(b, 0xA5);
  EXPECT_EQ(usart.overruns(), 1u);
}

TEST_F(Stm32, WatchdogUnlocksConfiguresReloadsThenStarts) {
  st::IwdgRegs w{};
  st::IndependentWatchdog<RecordingBus> dog(w);
  dog.start(50);
  EXPECT_EQ(writes_to(w), (Seq{{0x00, 0x5555}, {0x04, 3}, {0x08, 50}, {0x00, 0xAAAA}, {0x00, 0xCCCC}}));
  RecordingBus::log.clear();
  dog.kick();
  EXPECT_EQ(writes_to(w), (Seq{{0x00, 0xAAAA}}));
  RecordingBus::log.clear();
  dog.start(100000);  // beyond the 12-bit reload: clipped, never wrapped to a short timeout
  EXPECT_EQ(w.RLR, 4095u);
}

TEST_F(Stm32, SysTickLoadAndPendingTicks) {
  st::SysTickRegs s{};
  st::SysTickTimer<RecordingBus> t(s, 168'000'000u);
  t.start(1000);
  EXPECT_EQ(writes_to(s), (Seq{{0x00, 0}, {0x04, 167'999}, {0x08, 0}, {0x00, 7}}));
  EXPECT_EQ(t.take(), 0u);
  t.on_interrupt();
  t.on_interrupt();
  t.on_interrupt();
  EXPECT_EQ(t.take(), 3u);  // three periods elapsed: the scheduler sees the missed ones
  EXPECT_EQ(t.take(), 0u);
}

TEST_F(Stm32, ClockSetupGivesUpWithoutReadyBitsAndStaysOnHsi) {
  st::RccRegs rcc{};
  st::FlashRegs flash{};
  const st::ClockResult r = st::clock_setup<RecordingBus>(rcc, flash, 1000);
  EXPECT_FALSE(r.pll);
  EXPECT_EQ(r.sysclk_hz, 16'000'000u);
  EXPECT_EQ(flash.ACR, 0u);      // never raised the wait states: nothing switched
  EXPECT_EQ(rcc.CFGR, 0u);
  EXPECT_EQ(writes_to(rcc).size(), 1u);  // only HSEON
}

namespace {
// An RCC whose ready bits follow their enable bits, as the silicon's do.
struct LiveRccBus {
  static inline st::RccRegs* rcc = nullptr;
  static void write(st::Reg& r, std::uint32_t v) {
    RecordingBus::write(r, v);
    if (rcc != nullptr && &r == &rcc->CR) r = v | ((v & (1u << 16)) << 1) | ((v & (1u << 24)) << 1);
    if (rcc != nullptr && &r == &rcc->CFGR) r = (v & ~0xCu) | ((v & 3u) << 2);
  }
  static std::uint32_t read(const st::Reg& r) { return r; }
};
}  // namespace

TEST_F(Stm32, ClockSetupRaisesFlashWaitStatesBeforeSwitchingToThePll) {
  st::RccRegs rcc{};
  st::FlashRegs flash{};
  LiveRccBus::rcc = &rcc;
  const st::ClockResult r = st::clock_setup<LiveRccBus>(rcc, flash, 1000);
  LiveRccBus::rcc = nullptr;
  EXPECT_TRUE(r.pll);
  EXPECT_EQ(r.sysclk_hz, 168'000'000u);
  EXPECT_EQ(r.apb1_hz, 42'000'000u);
  std::ptrdiff_t acr_at = -1, sw_at = -1, i = 0;
  for (const auto& w : RecordingBus::log) {
    if (w.reg == &flash.ACR) acr_at = i;
    if (w.reg == &rcc.CFGR && (w.value & 3u) == 2u) sw_at = i;
    ++i;
  }
  ASSERT_GE(acr_at, 0);
  ASSERT_GE(sw_at, 0);
  EXPECT_LT(acr_at, sw_at);
  EXPECT_EQ(flash.ACR & 0xFu, 5u);
  EXPECT_EQ(rcc.PLLCFGR, 8u | (336u << 6) | (1u << 22) | (7u << 24));
}

TEST_F(Stm32, ServoPulsesFollowCalibrationAndClip) {
  st::TimRegs t{};
  st::AdcRegs adc{};
  std::array<st::ServoCalibration, 3> cal{};
  cal[1].theta_centre = core::Angle::from(-1.5707963267948966);
  st::PwmServos<RecordingBus> servos(t, adc, 84'000'000u, cal);
  servos.start();
  EXPECT_EQ(t.PSC, 83u);
  EXPECT_EQ(t.ARR, 19'999u);
  EXPECT_EQ(t.CCR1, 1500u);
  servos.set_targets({core::Angle::from(0.5), core::Angle::from(-1.5707963267948966), core::Angle::from(7.0)}, {});
  EXPECT_EQ(t.CCR1, 1500u + 319u);  // 0.5 rad · 637 µs/rad = 318.5 → 319
  EXPECT_EQ(t.CCR2, 1500u);         // at its own centre
  EXPECT_EQ(t.CCR3, 2500u);         // clipped to max
}

TEST_F(Stm32, ServoFeedbackFromInjectedAdcAndStaleDetection) {
  st::TimRegs t{};
  st::AdcRegs adc{};
  st::PwmServos<RecordingBus> servos(t, adc, 84'000'000u, {});
  servos.start();
  EXPECT_FALSE(servos.read().valid);  // no conversion yet
  adc.SR = st::adc_bits::kSrJeoc;
  adc.JDR1 = 2048 + 100;
  adc.JDR2 = 2048;
  adc.JDR3 = 2048 - 1000;
  const wmm::hal::JointReading r = servos.read();
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.theta[0].raw(), 100 * core::Angle::from(0.0015).raw());
  EXPECT_EQ(r.theta[1].raw(), 0);
  EXPECT_EQ(r.theta[2].raw(), -1000 * core::Angle::from(0.0015).raw());
  EXPECT_EQ(adc.SR, 0u);                           // JEOC cleared
  EXPECT_NE(adc.CR2 & st::adc_bits::kCr2Jswstart, 0u);  // next conversion started
  EXPECT_TRUE(servos.read().valid);   // one tick without a conversion: still current
  EXPECT_TRUE(servos.read().valid);
  EXPECT_FALSE(servos.read().valid);  // the third: stale
}

// --- pin map ------------------------------------------------------------------------------

namespace {

std::uint32_t field2(std::uint32_t reg, unsigned pin) { return (reg >> (2u * pin)) & 3u; }
std::uint32_t af_of(const st::GpioRegs& g, unsigned pin) {
  return ((pin < 8u ? g.AFRL : g.AFRH) >> (4u * (pin & 7u))) & 0xFu;
}

}  // namespace

TEST_F(Stm32, PinMapMatchesTheDatasheetAlternateFunctions) {
  using st::PinRole, st::Port, st::PinMode;
  struct Want {
    PinRole role;
    Port port;
    unsigned pin;
    PinMode mode;
    unsigned af;
  };
  // DS8626 table 9: USART1 PA9/PA10 AF7, USART2 PD5/PD6 AF7, TIM3 PA6/PA7 AF2, TIM4 PB6/PB7
  // AF2, TIM1 CH1..4 PE9/PE11/PE13/PE14 AF1, TIM5 CH1..3 PA0..PA2 AF2, ADC123_IN10..12 PC0..PC2.
  const Want want[] = {
      {PinRole::host_tx, Port::A, 9, PinMode::alternate, 7},       {PinRole::host_rx, Port::A, 10, PinMode::alternate, 7},
      {PinRole::seam_tx, Port::D, 5, PinMode::alternate, 7},       {PinRole::seam_rx, Port::D, 6, PinMode::alternate, 7},
      {PinRole::enc_right_a, Port::A, 6, PinMode::alternate, 2},   {PinRole::enc_right_b, Port::A, 7, PinMode::alternate, 2},
      {PinRole::enc_left_a, Port::B, 6, PinMode::alternate, 2},    {PinRole::enc_left_b, Port::B, 7, PinMode::alternate, 2},
      {PinRole::pwm_right_in1, Port::E, 9, PinMode::alternate, 1}, {PinRole::pwm_right_in2, Port::E, 11, PinMode::alternate, 1},
      {PinRole::pwm_left_in1, Port::E, 13, PinMode::alternate, 1}, {PinRole::pwm_left_in2, Port::E, 14, PinMode::alternate, 1},
      {PinRole::servo1, Port::A, 0, PinMode::alternate, 2},        {PinRole::servo2, Port::A, 1, PinMode::alternate, 2},
      {PinRole::servo3, Port::A, 2, PinMode::alternate, 2},        {PinRole::servo1_fb, Port::C, 0, PinMode::analog, 0},
      {PinRole::servo2_fb, Port::C, 1, PinMode::analog, 0},        {PinRole::servo3_fb, Port::C, 2, PinMode::analog, 0},
      {PinRole::torch, Port::B, 5, PinMode::output, 0},
  };
  ASSERT_EQ(std::size(want), st::kBoardPins.size());
  for (const Want& w : want) {
    const st::PinConfig& p = st::pin_of(w.role);
    EXPECT_EQ(p.role, w.role);
    EXPECT_EQ(p.port, w.port) << static_cast<int>(w.role);
    EXPECT_EQ(p.pin, w.pin) << static_cast<int>(w.role);
    EXPECT_EQ(p.mode, w.mode) << static_cast<int>(w.role);
    EXPECT_EQ(p.af, w.af) << static_cast<int>(w.role);
  }
}

TEST_F(Stm32, ConfigurePinsWritesModeAndAfOfItsPinsOnlyAndEnablesPortClocks) {
  st::RccRegs rcc{};
  rcc.AHB1ENR = 1u << 22;  // DMA2EN: another enable bit that must stay
  std::array<st::GpioRegs, 5> g{};
  // Unrelated pins already configured: every register filled with a pattern.
  for (auto& port : g) {
    port.MODER = 0xA5A5'A5A5u;
    port.OTYPER = 0xFFFFu;
    port.OSPEEDR = 0x5A5A'5A5Au;
    port.PUPDR = 0x9999'9999u;
    port.AFRL = 0xCCCC'CCCCu;
    port.AFRH = 0x3333'3333u;
  }
  const std::array<st::GpioRegs, 5> before = g;
  st::configure_pins<RecordingBus>(rcc, {&g[0], &g[1], &g[2], &g[3], &g[4]}, st::kBoardPins);
  EXPECT_EQ(rcc.AHB1ENR, (1u << 22) | 0x1Fu);  // GPIOA..GPIOE clocks

  for (std::size_t port = 0; port < 5; ++port) {
    for (unsigned pin = 0; pin < 16; ++pin) {
      const st::PinConfig* cfg = nullptr;
      for (const auto& p : st::kBoardPins) {
        if (static_cast<std::size_t>(p.port) == port && p.pin == pin) cfg = &p;
      }
      const auto& now = g[port];
      const auto& old = before[port];
      if (cfg == nullptr) {  // untouched
        EXPECT_EQ(field2(now.MODER, pin), field2(old.MODER, pin)) << port << ":" << pin;
        EXPECT_EQ(field2(now.OSPEEDR, pin), field2(old.OSPEEDR, pin)) << port << ":" << pin;
        EXPECT_EQ(field2(now.PUPDR, pin), field2(old.PUPDR, pin)) << port << ":" << pin;
        EXPECT_EQ((now.OTYPER >> pin) & 1u, (old.OTYPER >> pin) & 1u) << port << ":" << pin;
        EXPECT_EQ(af_of(now, pin), af_of(old, pin)) << port << ":" << pin;
        continue;
      }
      EXPECT_EQ(field2(now.MODER, pin), static_cast<std::uint32_t>(cfg->mode)) << port << ":" << pin;
      EXPECT_EQ(field2(now.OSPEEDR, pin), static_cast<std::uint32_t>(cfg->speed)) << port << ":" << pin;
      EXPECT_EQ(field2(now.PUPDR, pin), static_cast<std::uint32_t>(cfg->pull)) << port << ":" << pin;
      EXPECT_EQ((now.OTYPER >> pin) & 1u, 0u) << port << ":" << pin;  // push-pull
      if (cfg->mode == st::PinMode::alternate) {
        EXPECT_EQ(af_of(now, pin), cfg->af) << port << ":" << pin;
      } else {
        EXPECT_EQ(af_of(now, pin), af_of(old, pin)) << port << ":" << pin;
      }
    }
  }
  // Spot checks in raw register terms: USART1 TX/RX = PA9/PA10 AF7, mode AF (0b10).
  EXPECT_EQ((g[0].MODER >> 18) & 0xFu, 0xAu);
  EXPECT_EQ((g[0].AFRH >> 4) & 0xFFu, 0x77u);
  EXPECT_EQ(g[2].MODER & 0x3Fu, 0x3Fu);  // PC0..PC2 analog
}

TEST_F(Stm32, ConfigurePinsSetsAfBeforeModeAndOutputsLowBeforeMode) {
  st::RccRegs rcc{};
  std::array<st::GpioRegs, 5> g{};
  st::configure_pins<RecordingBus>(rcc, {&g[0], &g[1], &g[2], &g[3], &g[4]}, st::kBoardPins);
  // The first write of all is the clock enable.
  ASSERT_FALSE(RecordingBus::log.empty());
  EXPECT_EQ(RecordingBus::log.front().reg, &rcc.AHB1ENR);
  // Port B: the torch's BSRR reset (bit 5 + 16) precedes the MODER write making PB5 an output.
  const Seq b = writes_to(g[1]);
  std::size_t bsrr = b.size(), moder_out = b.size();
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b[i].first == 0x18 && b[i].second == (1u << 21)) bsrr = i;
    if (b[i].first == 0x00 && ((b[i].second >> 10) & 3u) == 1u && moder_out == b.size()) moder_out = i;
  }
  ASSERT_LT(bsrr, b.size());
  ASSERT_LT(moder_out, b.size());
  EXPECT_LT(bsrr, moder_out);
  // Port A, PA9: AFRH nibble 1 = 7 is written before MODER bits 18..19 become 0b10.
  const Seq a = writes_to(g[0]);
  std::size_t afr = a.size(), moder_af = a.size();
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].first == 0x24 && ((a[i].second >> 4) & 0xFu) == 7u && afr == a.size()) afr = i;
    if (a[i].first == 0x00 && ((a[i].second >> 18) & 3u) == 2u && moder_af == a.size()) moder_af = i;
  }
  ASSERT_LT(afr, a.size());
  ASSERT_LT(moder_af, a.size());
  EXPECT_LT(afr, moder_af);
}
