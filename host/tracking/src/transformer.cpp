#include "htetro_host/transformer.hpp"

#include <cmath>
#include <cstdio>

#include "htetro_host/link_client.hpp"
#include "htetro_host/mask_text.hpp"

namespace htetro::host {

namespace {

constexpr uint8_t kPhaseDone = 4;    // fw::MovePhase::Done
constexpr uint8_t kPhaseFailed = 5;  // fw::MovePhase::Failed

std::string step_name(int index, int count, const htetro::PlanStep& s) {
  char b[96];
  std::snprintf(b, sizeof b, "step %d/%d: hinge %d %d -> %d deg", index + 1, count, s.hinge + 1, s.from_deg,
                s.to_deg);
  return b;
}

}  // namespace

std::string describe_move_failure(const htetro::PlanStep& step, const ModuleTelemetry& t) {
  const uint8_t opened = static_cast<uint8_t>(step.locks_held & ~t.frame.switches);
  char b[256];
  if ((t.frame.faults & link::fault::kShapeMismatch) && opened) {
    std::snprintf(b, sizeof b, "morphology failure: switch %s of a latched hinge opened (faults %s)",
                  mask_items(opened).c_str(), fault_names(t.frame.faults).c_str());
  } else if (t.frame.faults & link::fault::kHingeStall) {
    std::snprintf(b, sizeof b, "hinge %d stalled: switch %s did not close (estimated %.1f of %d deg)",
                  step.hinge + 1, mask_items(step.switches_confirm).c_str(),
                  t.hinge_estimate() * 180.0 / M_PI, step.to_deg);
  } else if (t.frame.faults) {
    std::snprintf(b, sizeof b, "the firmware stopped the move (faults %s)",
                  fault_names(t.frame.faults).c_str());
  } else {
    std::snprintf(b, sizeof b, "the move ended without latching (switches %s)",
                  mask_items(t.frame.switches).c_str());
  }
  return b;
}

TransformResult transform_robot(RobotInterface& robot, htetro::Shape from, htetro::Shape to,
                                std::ostream* progress, const TelemetryObserver& on_telemetry,
                                const TransformOptions& opt) {
  TransformResult r;
  r.plan = htetro::plan_transformation<double>(from, to);
  if (r.plan.status != htetro::PlanStatus::Ok) {
    r.error = std::string("no plan from ") + htetro::shape_letter(from) + " to " + htetro::shape_letter(to) +
              ": " + htetro::plan_status_name(r.plan.status);
    return r;
  }
  const double t_start = robot.now();
  htetro::HingeAnglesDeg h = r.plan.start;
  for (int k = 0; k < r.plan.step_count; ++k) {
    const htetro::PlanStep& s = r.plan.step[k];
    const std::string name = step_name(k, r.plan.step_count, s);
    if (robot.move_hinge(s.hinge, s.to_deg) != LinkStatus::Ok) {
      r.error = name + ": refused: " + robot.last_error();
      return r;
    }
    h.h[s.hinge] = s.to_deg;
    const uint8_t expected = htetro::lattice_state_index(h);
    const double t0 = robot.now();
    double last_sent = t0;
    bool done = false;
    while (!done) {
      if (robot.wait_for(opt.poll) != LinkStatus::Ok &&
          robot.last_error().find("fault") == std::string::npos) {
        r.error = name + ": " + robot.last_error();
        return r;
      }
      const std::optional<ModuleTelemetry> t = robot.receive_telemetry();
      if (t) {
        if (on_telemetry) on_telemetry(*t);
        if (t->frame.faults != 0 || t->frame.move_phase() == kPhaseFailed) {
          r.error = name + ": " + describe_move_failure(s, *t);
          return r;
        }
        done = t->frame.move_phase() == kPhaseDone && t->frame.lattice == expected && !t->transforming();
      }
      const double now = robot.now();
      if (!done && now - last_sent >= opt.keep_alive) {
        robot.move_hinge(s.hinge, s.to_deg);  // keep-alive; refused once the move has ended
        last_sent = now;
      }
      if (!done && now - t0 > opt.step_timeout) {
        r.error =
            name + ": no confirmation within " + std::to_string(static_cast<int>(opt.step_timeout)) + " s";
        return r;
      }
    }
    const double took = robot.now() - t0;
    r.step_seconds.push_back(took);
    ++r.steps_done;
    if (progress) {
      char b[160];
      std::snprintf(b, sizeof b, "%s: latched in %.2f s (switch %s closed)\n", name.c_str(), took,
                    mask_items(s.switches_confirm).c_str());
      *progress << b << std::flush;
    }
  }
  r.seconds = robot.now() - t_start;
  r.ok = true;
  return r;
}

}  // namespace htetro::host
