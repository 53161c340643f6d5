// Firmware: one hinge move of a shape transformation as a firmware state
// (docs/transformation.md, "Executing a move"; the state machine is
// app/hinge_mover.hpp, the kinematics the core's hinge_move.hpp).
#include "app/firmware.hpp"
#include "htetro/transform_plan.hpp"

namespace htetro {
namespace fw {

namespace {

/// The named shape whose hinge angles are h, if any.
bool shape_of_lattice(const HingeAnglesDeg& h, Shape* out) {
  for (uint8_t s = 0; s < kShapeCount; ++s) {
    const HingeAnglesDeg a = hinge_angles_deg(static_cast<Shape>(s));
    if (a.h[0] == h.h[0] && a.h[1] == h.h[1] && a.h[2] == h.h[2]) {
      *out = static_cast<Shape>(s);
      return true;
    }
  }
  return false;
}

}  // namespace

link::Error Firmware::move_hinge(uint8_t hinge, int16_t to_deg) {
  if (hinge >= kHingeCount || (to_deg != 0 && to_deg != 90 && to_deg != 180)) return link::Error::OutOfRange;
  if (mode_ == link::RunMode::Transform && mover_.active()) {
    if (mover_.hinge() != hinge || mover_.target_deg() != to_deg) return link::Error::WrongState;
    note_command();  // the keep-alive of the running move
    return link::Error::Ok;
  }
  if (faults_ & link::fault::kMotionBlocking) return link::Error::FaultLatched;
  if (!at_rest()) return link::Error::WrongState;
  if (!lock_.locked()) return link::Error::WrongState;
  const HingeAnglesDeg from = lock_.lattice();
  if (from.h[hinge] == to_deg) return link::Error::OutOfRange;
  // The collision-free moves of the lattice (block_overlap.hpp sweep check,
  // precomputed: transform_plan.hpp).
  const TransitionGraph g = default_transition_graph();
  const uint8_t state = lattice_state_index(from);
  const uint8_t move_bit = static_cast<uint8_t>(kLatticeValues * hinge + to_deg / kLatticeStepDeg);
  if (((g.free_move[state] >> move_bit) & 1u) == 0) return link::Error::NoFreeMove;
  mover_.start(from, hinge, to_deg, hal_.clock->micros(), controller_.params());
  lock_.begin_move();
  lock_.set_magnets(mover_.magnets());
  hal_.magnets->set_mask(lock_.magnets());
  mode_ = link::RunMode::Transform;
  note_command();
  return link::Error::Ok;
}

void Firmware::measure_wheel_rates(float dt) {
  const float to_rad_s = 2.0f * sm::pi<float>() / (cfg_.motor.counts_per_wheel_rev() * dt);
  for (uint8_t i = 0; i < 4; ++i) {
    const int32_t l = bus_.encoder(i, 0), r = bus_.encoder(i, 1);
    const float dl = static_cast<float>(l - last_counts_[i][0]) * to_rad_s;
    const float dr = static_cast<float>(r - last_counts_[i][1]) * to_rad_s;
    wheel_rate_left_[i] = dl;
    wheel_rate_right_[i] = dr;
    last_counts_[i][0] = l;
    last_counts_[i][1] = r;
  }
}

WheelSet Firmware::run_move(float dt, uint8_t opened) {
  float beta[4];  // the calibrated angles in rad (float only on transform ticks)
  for (uint8_t i = 0; i < 4; ++i) beta[i] = static_cast<float>(beta_e4_[i]) * 1e-4f;
  const MoveInputs in = {beta, wheel_rate_left_,    wheel_rate_right_, debouncer_.stable(), opened,
                         dt,   hal_.clock->micros()};
  WheelSet w;
  const MoveEnd end = mover_.update(in, controller_.params(), &w);
  lock_.set_magnets(mover_.magnets());
  hal_.magnets->set_mask(lock_.magnets());
  switch (end) {
    case MoveEnd::None:
      break;
    case MoveEnd::Done: {
      const HingeAnglesDeg h = mover_.lattice();
      Shape s = active_shape_;
      const bool named = shape_of_lattice(h, &s);
      if (named) {
        // A named shape: its lock-table entry (configurable) from now on.
        const LockEntry& e = cfg_.lock.shape[static_cast<uint8_t>(s)];
        lock_.adopt(h, true, s, e.switches, static_cast<uint8_t>(e.magnets | mover_.magnets()));
        active_shape_ = s;
        controller_.set_shape(s);
      } else {
        lock_.adopt(h, false, active_shape_, lock_mask(h), mover_.magnets());
      }
      hal_.magnets->set_mask(lock_.magnets());
      mode_ = link::RunMode::Idle;
      break;
    }
    case MoveEnd::Morphology:
      latch(link::fault::kShapeMismatch);
      lock_.lose(mover_.magnets());
      mode_ = link::RunMode::Idle;
      break;
    case MoveEnd::Stalled:
      latch(link::fault::kHingeStall);
      lock_.lose(mover_.magnets());
      mode_ = link::RunMode::Idle;
      break;
  }
  return w;
}

void Firmware::abort_move() {
  if (!mover_.active()) return;
  if (mover_.phase() == MovePhase::Steering) {
    // Nothing was released: the start state is still latched.
    const HingeAnglesDeg h = mover_.lattice();
    Shape s = active_shape_;
    const bool named = shape_of_lattice(h, &s);
    lock_.adopt(h, named, s, named ? cfg_.lock.shape[static_cast<uint8_t>(s)].switches : lock_mask(h),
                mover_.magnets());
  } else {
    lock_.lose(static_cast<uint8_t>(mover_.magnets()));
  }
  mover_.abort();
  hal_.magnets->set_mask(lock_.magnets());
}

}  // namespace fw
}  // namespace htetro
