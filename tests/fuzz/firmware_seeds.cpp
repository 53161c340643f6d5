// The firmware fuzzer's seed scripts: valid command sequences a host sends,
// each ending in silence so the watchdog check runs on a robot that moved.
#include "firmware_rig.hpp"
#include "htetro/link/link.hpp"
#include "htetro/transform_plan.hpp"

namespace htetro_fuzz {

namespace hl = htetro::link;
using htetro::Shape;

namespace {

template <typename M>
std::vector<uint8_t> payload(const M& m) {
  uint8_t buf[hl::kMaxPayload];
  const size_t n = hl::encode(m, buf, sizeof buf);
  return std::vector<uint8_t>(buf, buf + n);
}

/// Handshake, the switches of `s` closed, ConfirmShape s, the lock latched.
Script locked_in(Shape s) {
  Script sc;
  sc.command(payload(hl::HelloCmd{0, hl::kProtocolVersion})).wait_ms(30);
  sc.lock_switches(static_cast<uint8_t>(s)).wait_ms(40);
  sc.command(payload(hl::SetShapeCmd{0, s})).wait_ms(20);
  sc.command(payload(hl::ConfirmShapeCmd{0, s})).wait_ms(60);
  return sc;
}

/// A held twist resent every 100 ms for `ms`.
void drive(Script* sc, float vx, float vy, float omega, uint32_t ms) {
  for (uint32_t t = 0; t < ms; t += 100) sc->command(payload(hl::TwistCmd{0, vx, vy, omega})).wait_ms(100);
}

}  // namespace

std::vector<Seed> firmware_seeds() {
  std::vector<Seed> out;
  {
    Script sc = locked_in(Shape::O);
    drive(&sc, 0.2f, 0.0f, 0.0f, 800);
    drive(&sc, 0.1f, 0.05f, 0.4f, 600);
    sc.command(payload(hl::StopCmd{0})).wait_ms(100).silence();
    out.push_back({"twist_then_stop", sc.bytes()});
  }
  {
    Script sc = locked_in(Shape::I);
    drive(&sc, 0.0f, 0.15f, 0.0f, 600);
    sc.silence().silence();  // the host goes quiet mid-motion: the watchdog stops it
    out.push_back({"twist_then_silence", sc.bytes()});
  }
  {
    Script sc = locked_in(Shape::L);
    for (int i = 0; i < 6; ++i) {
      sc.command(payload(hl::IcrTwistCmd{0, 0.3f, 0.15f, 0.2f})).wait_ms(100);
    }
    sc.switches(0).wait_ms(60);  // a latched hinge opens under motion: morphology stop
    sc.command(payload(hl::ClearFaultsCmd{0, hl::fault::kAll})).wait_ms(40).silence();
    out.push_back({"icr_twist_morphology", sc.bytes()});
  }
  {
    Script sc = locked_in(Shape::T);
    for (int i = 0; i < 6; ++i) {
      sc.command(payload(hl::DriveAllCmd{0, {2.0f, 2.0f, -1.0f, 1.0f, 3.0f, -3.0f, 0.5f, 0.5f}}))
          .wait_ms(100);
    }
    sc.command(payload(hl::DriveModuleCmd{0, 2, 4.0f, -4.0f})).wait_ms(100);
    sc.command(payload(hl::SetShapeCmd{0, Shape::S})).wait_ms(20);  // refused while driving
    sc.command(payload(hl::ReleaseLockCmd{0})).wait_ms(20);         // refused while driving
    sc.command(payload(hl::StopCmd{0})).wait_ms(100).silence();
    out.push_back({"direct_drive", sc.bytes()});
  }
  {
    Script sc = locked_in(Shape::Z);
    sc.command(payload(hl::ReleaseLockCmd{0})).wait_ms(40);
    sc.command(payload(hl::SetParamCmd{0, static_cast<uint8_t>(hl::ParamId::ManualWheelRate), 1.5f}))
        .wait_ms(20);
    for (int i = 0; i < 5; ++i) {
      sc.command(payload(hl::DriveModuleCmd{0, 1, 2.5f, -2.5f})).wait_ms(100);
    }
    sc.command(payload(hl::TwistCmd{0, 0.1f, 0.0f, 0.0f})).wait_ms(40);  // refused: unlocked
    sc.silence();
    out.push_back({"manual_mode_unlocked", sc.bytes()});
  }
  {
    Script sc = locked_in(Shape::J);
    sc.command(payload(hl::SetParamCmd{0, static_cast<uint8_t>(hl::ParamId::WheelRateMax), 4.0f}))
        .wait_ms(20);
    sc.command(payload(hl::SetParamCmd{0, static_cast<uint8_t>(hl::ParamId::WatchdogTimeout), 0.5f}))
        .wait_ms(20);
    sc.command(payload(hl::GetParamCmd{0, static_cast<uint8_t>(hl::ParamId::WheelRateMax)})).wait_ms(20);
    drive(&sc, 0.5f, 0.0f, 1.0f, 500);
    sc.silence();
    out.push_back({"params_then_drive", sc.bytes()});
  }
  {
    // The first move of O -> I, keep-alive resent; the fakes' encoders do not
    // follow, so the move ends in a stall or is stopped.
    Script sc = locked_in(Shape::O);
    const htetro::TransformPlan plan = htetro::plan_transformation<float>(Shape::O, Shape::I);
    const uint8_t hinge = plan.step_count > 0 ? plan.step[0].hinge : 0;
    const int16_t to = plan.step_count > 0 ? plan.step[0].to_deg : 0;
    for (int i = 0; i < 10; ++i) sc.command(payload(hl::MoveHingeCmd{0, hinge, to})).wait_ms(100);
    sc.command(payload(hl::StopCmd{0})).wait_ms(60).silence();
    out.push_back({"hinge_move", sc.bytes()});
  }
  {
    Script sc = locked_in(Shape::S);
    drive(&sc, 0.2f, 0.0f, 0.0f, 300);
    sc.replay().replay().wait_ms(40);                    // stale seqs: refused
    sc.raw({0x00, 0x13, 0x37, 0x00, 0xFF}).wait_ms(20);  // noise
    sc.encoder(2, 1, 100).wait_ms(60);                   // a steering encoder stops answering
    sc.encoder(2, 0, 100).silence();
    out.push_back({"replay_noise_encoder_fault", sc.bytes()});
  }
  return out;
}

}  // namespace htetro_fuzz
