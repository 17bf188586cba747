// The Kobuki protocol parser, base control encoding and the base's odometry, command watchdog
// and hazards, against byte streams written from the specification (wire.hpp).

#include <gtest/gtest.h>

#include <cmath>

#include "activeslam/drivers/kobuki_base.hpp"
#include "activeslam/drivers/kobuki_protocol.hpp"
#include "drivers/wire.hpp"

using namespace activeslam::drivers;
namespace wire = activeslam::testing::wire;

namespace {

std::vector<kobuki::Feedback> parse(kobuki::FeedbackParser& p, const wire::Bytes& b) {
  std::vector<kobuki::Feedback> out;
  p.feed(b.data(), b.size(), out);
  return out;
}

wire::KobukiState state(int ms, int left, int right) {
  wire::KobukiState s;
  s.timestamp_ms = static_cast<std::uint16_t>(ms);
  s.left_ticks = static_cast<std::uint16_t>(left);
  s.right_ticks = static_cast<std::uint16_t>(right);
  return s;
}

}  // namespace

TEST(KobukiParser, DecodesEveryFieldWholeOrByteByByte) {
  wire::KobukiState s = state(1234, 40000, 123);
  s.bumper = kobuki::kBumperLeft;
  s.cliff = kobuki::kCliffCentral;
  s.wheel_drop = kobuki::kWheelDropRight;
  s.angle_centideg = -9000;
  s.angle_rate_centidegps = 150;
  const wire::Bytes b = wire::kobuki_feedback(s);
  kobuki::FeedbackParser whole, bytewise;
  const auto a = parse(whole, b);
  std::vector<kobuki::Feedback> c;
  for (std::uint8_t x : b) bytewise.feed(&x, 1, c);
  for (const std::vector<kobuki::Feedback>* v : {&a, static_cast<const std::vector<kobuki::Feedback>*>(&c)}) {
    ASSERT_EQ(v->size(), 1u);
    const auto& fb = (*v)[0];
    ASSERT_TRUE(fb.basic && fb.inertial);
    EXPECT_EQ(fb.basic->timestamp_ms, 1234);
    EXPECT_EQ(fb.basic->left_encoder, 40000);
    EXPECT_EQ(fb.basic->right_encoder, 123);
    EXPECT_EQ(fb.basic->bumper, kobuki::kBumperLeft);
    EXPECT_EQ(fb.basic->cliff, kobuki::kCliffCentral);
    EXPECT_EQ(fb.basic->wheel_drop, kobuki::kWheelDropRight);
    EXPECT_EQ(fb.basic->battery_decivolt, 160);
    EXPECT_EQ(fb.inertial->angle_centideg, -9000);
    EXPECT_EQ(fb.inertial->angle_rate_centidegps, 150);
  }
  EXPECT_EQ(whole.stats().packets, 1u);
  EXPECT_EQ(whole.stats().skipped_bytes, 0u);
  EXPECT_EQ(whole.pending(), 0u);
}

TEST(KobukiParser, SkipsGarbageAndCountsIt) {
  wire::Bytes b{0x00, 0xAA, 0x13, 0x55, 0xFF};
  const wire::Bytes p = wire::kobuki_feedback(state(1, 2, 3));
  b.insert(b.end(), p.begin(), p.end());
  b.insert(b.end(), {0xAA, 0xAA, 0x01});
  b.insert(b.end(), p.begin(), p.end());
  kobuki::FeedbackParser parser;
  EXPECT_EQ(parse(parser, b).size(), 2u);
  EXPECT_EQ(parser.stats().skipped_bytes, 8u);
  EXPECT_EQ(parser.stats().bad_checksum, 0u);
}

TEST(KobukiParser, DropsAWrongChecksumAndKeepsTheNextPacket) {
  wire::Bytes bad = wire::kobuki_feedback(state(10, 100, 100));
  bad.back() ^= 0x01;
  const wire::Bytes good = wire::kobuki_feedback(state(30, 200, 200));
  wire::Bytes b = bad;
  b.insert(b.end(), good.begin(), good.end());
  kobuki::FeedbackParser parser;
  const auto out = parse(parser, b);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].basic->timestamp_ms, 30);
  EXPECT_EQ(parser.stats().bad_checksum, 1u);
}

TEST(KobukiParser, RecoversThePacketAfterATruncatedOne) {
  const wire::Bytes p = wire::kobuki_feedback(state(10, 100, 100));
  wire::Bytes b(p.begin(), p.begin() + 12);  // cut mid-payload: its length swallows the next
  const wire::Bytes good = wire::kobuki_feedback(state(30, 200, 200));
  b.insert(b.end(), good.begin(), good.end());
  b.insert(b.end(), good.begin(), good.end());
  kobuki::FeedbackParser parser;
  const auto out = parse(parser, b);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].basic->timestamp_ms, 30);
  EXPECT_GE(parser.stats().bad_checksum + parser.stats().bad_payload, 1u);
}

TEST(KobukiParser, SkipsUnknownSubPayloadsByTheirSize) {
  wire::Bytes p = wire::kobuki_feedback(state(5, 6, 7), false);
  // Insert a docking IR sub-payload (id 3, 3 bytes) and fix length and checksum.
  p.pop_back();
  p.insert(p.end(), {3, 3, 9, 9, 9});
  p[2] = static_cast<std::uint8_t>(p.size() - 3);
  std::uint8_t cs = 0;
  for (std::size_t i = 2; i < p.size(); ++i) cs ^= p[i];
  p.push_back(cs);
  kobuki::FeedbackParser parser;
  const auto out = parse(parser, p);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].basic->left_encoder, 6);
  EXPECT_EQ(parser.stats().unknown_subpayloads, 1u);
}

TEST(KobukiCommand, EncodesTheSpecificationsBytes) {
  // 0.2 m/s straight: speed 200 mm/s = 0x00C8, radius 0.
  EXPECT_EQ(kobuki::encode_base_control(kobuki::to_base_control(0.2, 0.0)),
            (std::vector<std::uint8_t>{0xAA, 0x55, 0x06, 0x01, 0x04, 0xC8, 0x00, 0x00, 0x00, 0xCB}));
  // Turning in place at 1 rad/s: radius 1, speed = track/2 * omega = 115 mm/s.
  const auto spin = kobuki::to_base_control(0.0, 1.0);
  EXPECT_EQ(spin.radius_mm, 1);
  EXPECT_EQ(spin.speed_mmps, 115);
  const auto back = kobuki::to_base_control(-0.1, 0.0);
  EXPECT_EQ(back.speed_mmps, -100);
  EXPECT_EQ(back.radius_mm, 0);
}

TEST(KobukiCommand, ArcsRoundTripThroughWhatTheBaseDoes) {
  for (double v : {-0.3, -0.05, 0.1, 0.4})
    for (double w : {-1.0, -0.3, 0.2, 0.9}) {
      const auto c = kobuki::to_base_control(v, w);
      double v2, w2;
      wire::base_control_to_twist(c.speed_mmps, c.radius_mm, kobuki::kWheelBase_m, v2, w2);
      EXPECT_NEAR(v2, v, 0.004) << v << " " << w;
      EXPECT_NEAR(w2, w, 0.01) << v << " " << w;
    }
  // A circle too wide for the int16 radius goes straight.
  const auto c = kobuki::to_base_control(0.5, 0.001);
  EXPECT_EQ(c.radius_mm, 0);
  EXPECT_EQ(c.speed_mmps, 500);
}

namespace {
// Feeds the base packets of the emulated state, 20 ms apart from t0.
struct Feeder {
  KobukiBase base;
  kobuki::FeedbackParser parser;
  std::vector<HazardEvent> events;
  std::int64_t t_us = 1'000'000'000;
  explicit Feeder(const KobukiParams& p = {}) : base(p) {}
  void send(const wire::KobukiState& s) {
    std::vector<kobuki::Feedback> fbs;
    const auto b = wire::kobuki_feedback(s);
    parser.feed(b.data(), b.size(), fbs);
    for (const auto& fb : fbs) base.on_feedback(fb, t_us, events);
    t_us += 20000;
  }
};
}  // namespace

TEST(KobukiOdometry, StraightAcrossTheEncoderWrap) {
  Feeder f;
  wire::KobukiState s = state(0, 65000, 65000);
  f.send(s);
  // 1 m in 50 packets of 234.5 ticks each, both wheels, across 65535 -> 0.
  const double ticks_per_m = 1.0 / kobuki::kTickToMeter;
  double left = 65000;
  for (int k = 1; k <= 50; ++k) {
    left += ticks_per_m / 50;
    s.timestamp_ms = static_cast<std::uint16_t>(20 * k);
    s.left_ticks = s.right_ticks = static_cast<std::uint16_t>(std::lround(left) & 0xFFFF);
    f.send(s);
  }
  const auto o = *f.base.latest();
  EXPECT_NEAR(o.x_m, 1.0, 1e-3);
  EXPECT_NEAR(o.y_m, 0.0, 1e-9);
  EXPECT_NEAR(o.yaw_rad, 0.0, 1e-9);
  EXPECT_NEAR(o.v_mps, 1.0, 0.01);  // 1 m in 1 s
}

TEST(KobukiOdometry, TurnsByTheTicksOverTheTrack) {
  Feeder f;
  f.send(state(0, 0, 0));
  // A quarter turn counter-clockwise in place: each wheel runs pi/4 * track.
  const int ticks = static_cast<int>(std::lround(M_PI / 4 * kobuki::kWheelBase_m / kobuki::kTickToMeter));
  f.send(state(20, -ticks, ticks));
  const auto o = *f.base.latest();
  EXPECT_NEAR(o.yaw_rad, M_PI / 2, 1e-3);
  EXPECT_NEAR(o.x_m, 0.0, 1e-9);
  EXPECT_GT(o.omega_radps, 0.0);
}

TEST(KobukiOdometry, GyroYawAcrossItsWrapAt180) {
  KobukiParams p;
  p.yaw_source = YawSource::kGyro;
  Feeder f(p);
  wire::KobukiState s = state(0, 0, 0);
  s.angle_centideg = 17900;
  f.send(s);
  s.timestamp_ms = 20;
  s.angle_centideg = -17900;  // 2 deg further counter-clockwise, across +-180
  f.send(s);
  EXPECT_NEAR(f.base.latest()->yaw_rad, 2.0 * M_PI / 180, 1e-6);
}

TEST(KobukiOdometry, InterpolatesAtAScansTimeAndRefusesOutsideTheHistory) {
  Feeder f;
  const std::int64_t t0 = f.t_us;
  f.send(state(0, 0, 0));
  const int ticks = static_cast<int>(std::lround(0.01 / kobuki::kTickToMeter));  // 1 cm a packet
  f.send(state(20, ticks, ticks));
  f.send(state(40, 2 * ticks, 2 * ticks));
  const auto mid = f.base.odometry_at(t0 + 30000);
  ASSERT_TRUE(mid);
  EXPECT_EQ(mid->utime, t0 + 30000);
  EXPECT_NEAR(mid->x_m, 0.015, 1e-4);
  const auto ahead = f.base.odometry_at(t0 + 40000 + 50000);  // 50 ms past: extrapolated
  ASSERT_TRUE(ahead);
  EXPECT_NEAR(ahead->x_m, 0.02 + 0.5 * 0.05, 1e-3);
  EXPECT_FALSE(f.base.odometry_at(t0 + 40000 + 200000));
  EXPECT_FALSE(f.base.odometry_at(t0 - 1));
  EXPECT_EQ(f.base.stats().paired, 2u);
  EXPECT_EQ(f.base.stats().unpaired, 2u);
}

TEST(KobukiCommand, StopsWhenNoCommandCameForTheTimeout) {
  KobukiBase base;
  StopReason why;
  EXPECT_EQ(base.command(0, &why).speed_mmps, 0);
  EXPECT_EQ(why, StopReason::kNoCommand);
  base.set_command(0.3, 0.0, 1'000'000);
  EXPECT_EQ(base.command(1'400'000, &why).speed_mmps, 300);
  EXPECT_EQ(why, StopReason::kNone);
  EXPECT_EQ(base.command(1'501'000, &why).speed_mmps, 0);
  EXPECT_EQ(why, StopReason::kStaleCommand);
  base.command(1'600'000);
  EXPECT_EQ(base.stats().stale_command_stops, 1u);
  base.set_command(5.0, 0.0, 2'000'000);  // clamped to the Kobuki's 0.7 m/s
  EXPECT_EQ(base.command(2'000'000).speed_mmps, 700);
}

TEST(KobukiHazards, BumperStopsAndOnlyBackingOffMovesUntilANewCommand) {
  Feeder f;
  f.base.set_command(0.3, 0.0, 0);
  wire::KobukiState s = state(0, 0, 0);
  f.send(s);
  EXPECT_EQ(f.base.command(10).speed_mmps, 300);
  s.bumper = kobuki::kBumperCentral | kobuki::kBumperLeft;
  s.timestamp_ms = 20;
  f.send(s);
  ASSERT_EQ(f.events.size(), 1u);
  EXPECT_TRUE(f.events[0].active);
  EXPECT_EQ(f.events[0].hazard, Hazard::kBumper);
  EXPECT_EQ(f.events[0].detail, "bumper left central");
  StopReason why;
  EXPECT_EQ(f.base.command(20, &why).speed_mmps, 0);
  f.base.set_command(0.2, 0.0, 30);  // forward into it: refused
  EXPECT_EQ(f.base.command(40, &why).speed_mmps, 0);
  EXPECT_EQ(why, StopReason::kHazard);
  f.base.set_command(-0.1, 0.0, 50);  // backing off: allowed
  EXPECT_EQ(f.base.command(60).speed_mmps, -100);
  s.bumper = 0;
  s.timestamp_ms = 40;
  f.send(s);
  ASSERT_EQ(f.events.size(), 2u);
  EXPECT_FALSE(f.events[1].active);
  EXPECT_EQ(f.events[1].detail, "bumper cleared");
  EXPECT_EQ(f.base.stats().hazard_stops, 1u);
}

TEST(KobukiHazards, CliffAndWheelDropStopEverything) {
  for (int which = 0; which < 2; ++which) {
    Feeder f;
    wire::KobukiState s = state(0, 0, 0);
    f.send(s);
    (which ? s.wheel_drop : s.cliff) = 0x01;
    s.timestamp_ms = 20;
    f.send(s);
    f.base.set_command(-0.2, 0.5, 100);
    const auto c = f.base.command(110);
    EXPECT_EQ(c.speed_mmps, 0);
    EXPECT_EQ(c.radius_mm, 0);
    ASSERT_EQ(f.events.size(), 1u);
    EXPECT_EQ(f.events[0].detail, which ? "wheel_drop right" : "cliff right");
  }
}

TEST(KobukiOdometry, PacketsReadInOneGoKeepTheHistoryAndASetBackClockClearsIt) {
  KobukiBase base;
  kobuki::FeedbackParser parser;
  std::vector<HazardEvent> events;
  auto feed = [&](int ms, int ticks, std::int64_t t) {
    std::vector<kobuki::Feedback> fbs;
    const auto b = wire::kobuki_feedback(state(ms, ticks, ticks));
    parser.feed(b.data(), b.size(), fbs);
    base.on_feedback(fbs.at(0), t, events);
  };
  feed(0, 0, 1'000'000);
  feed(20, 100, 1'020'000);
  feed(40, 200, 1'020'000);  // same arrival time
  EXPECT_TRUE(base.odometry_at(1'000'000));
  EXPECT_EQ(base.latest()->utime, 1'020'001);
  feed(60, 300, 100'000);  // the wall clock set back by 0.9 s: kept apart
  EXPECT_TRUE(base.odometry_at(1'000'000));
  feed(80, 400, 10'000);  // and by more than a second: the history starts over
  EXPECT_FALSE(base.odometry_at(1'000'000));
  EXPECT_TRUE(base.odometry_at(10'000));
}
