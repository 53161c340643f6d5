// `htetro plan FROM TO` and `htetro plan --table`: the core's transformation
// planner (htetro/transform_plan.hpp) on the command line.
#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>

#include "htetro/transform_plan.hpp"
#include "htetro_host/cli.hpp"
#include "htetro_host/command_line.hpp"
#include "htetro_host/mask_text.hpp"

namespace htetro::host {

namespace {

std::string angles(const HingeAnglesDeg& h) {
  std::ostringstream s;
  s << '(' << h.h[0] << ", " << h.h[1] << ", " << h.h[2] << ')';
  return s.str();
}

bool parse_shape(const std::string& a, Shape* s) {
  return a.size() == 1 && shape_from_letter(a[0], s);
}

// Compact plan for the table cells: "h2 0→90, h1 0→180".
std::string compact(const TransformPlan& p) {
  std::string s;
  for (int j = 0; j < p.step_count; ++j) {
    if (j) s += ", ";
    s += "h" + std::to_string(p.step[j].hinge + 1) + " " + std::to_string(p.step[j].from_deg) + "→" +
         std::to_string(p.step[j].to_deg);
  }
  return s;
}

void print_table(const PlanOptions<double>& o, std::ostream& out) {
  const TransitionGraph g = build_transition_graph(o.clearance);
  const Shape order[kShapeCount] = {Shape::I, Shape::L, Shape::Z, Shape::O, Shape::T, Shape::S, Shape::J};
  out << "| from \\ to |";
  for (Shape b : order) out << ' ' << shape_letter(b) << " |";
  out << "\n|---|";
  for (int i = 0; i < kShapeCount; ++i) out << "---|";
  out << '\n';
  int planned = 0, lo = 100000, hi = 0;
  for (Shape a : order) {
    out << "| **" << shape_letter(a) << "** |";
    for (Shape b : order) {
      if (a == b) {
        out << " — |";
        continue;
      }
      const TransformPlan p =
          plan_on_graph(g, hinge_angles_deg(a), hinge_angles_deg(b), o.rest_at_lock_points);
      if (p.status != PlanStatus::Ok) {
        out << " none: " << plan_status_name(p.status) << " |";
        continue;
      }
      ++planned;
      lo = std::min<int>(lo, p.swept_deg);
      hi = std::max<int>(hi, p.swept_deg);
      out << ' ' << compact(p) << " (" << p.swept_deg << "°, " << int(p.step_count) << ") |";
    }
    out << '\n';
  }
  out << "\n" << planned << " of 42 transitions planned";
  if (planned > 0) out << ", swept " << lo << "° to " << hi << "°";
  out << " (clearance " << o.clearance << " l, rests " << (o.rest_at_lock_points ? "latched" : "unrestricted")
      << ").\n";
}

}  // namespace

int run_plan_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  PlanOptions<double> o;
  bool table = false, unlatched = false;
  std::string from_text, to_text;
  CLI::App app(
      "The core's transformation planner: the hinge moves from shape FROM to shape TO with the magnets each "
      "releases, the switches that confirm it and the locks held; or, with --table, the plans of all 42 "
      "transitions.",
      "htetro plan");
  app.add_option("FROM", from_text, "the shape the robot is in: one of I L Z O T S J (either case)")
      ->type_name("SHAPE");
  app.add_option("TO", to_text, "the shape to transform into: one of I L Z O T S J (either case)")
      ->type_name("SHAPE");
  app.add_flag("--table", table, "the plans of all 42 transitions as one Markdown table (takes no shapes)");
  app.add_option(
         "--clearance", o.clearance,
         "footprint clearance [fraction of the block side l]: how far two blocks' footprints stay apart")
      ->check(decimal_in(0.0, 0.2))
      ->capture_default_str();
  app.add_flag("--unlatched-rests", unlatched,
               "let a plan rest between moves at angles no magnet and switch set latches (default: only at "
               "latched angles)");
  if (const int rc = parse_command_line(app, args, out, err); rc >= 0) return rc;
  if (unlatched) o.rest_at_lock_points = false;
  std::vector<std::string> shapes;
  for (const std::string* s : {&from_text, &to_text})
    if (!s->empty()) shapes.push_back(*s);
  if (table) {
    if (!shapes.empty()) {
      err << "htetro plan: --table takes no shapes\n";
      return kExitBadInput;
    }
    print_table(o, out);
    return kExitOk;
  }
  if (shapes.size() != 2) {
    err << "htetro plan: expected FROM and TO shapes (one of I L Z O T S J)\n";
    return kExitBadInput;
  }
  Shape from, to;
  for (size_t i = 0; i < 2; ++i) {
    if (!parse_shape(shapes[i], i == 0 ? &from : &to)) {
      err << "htetro plan: unknown shape '" << shapes[i] << "' (one of I L Z O T S J)\n";
      return kExitBadInput;
    }
  }
  const TransformPlan p = plan_transformation(from, to, o);
  if (p.status != PlanStatus::Ok) {
    err << "htetro plan: no plan from " << shape_letter(from) << " to " << shape_letter(to) << ": "
        << plan_status_name(p.status) << '\n';
    return kExitBadInput;
  }
  out << "plan " << shape_letter(from) << " -> " << shape_letter(to) << ": hinges " << angles(p.start)
      << " -> " << angles(p.goal) << " deg, block 2 anchored\n";
  out << "step  hinge  from -> to [deg]  blocks moving  magnets released  switches confirm  locks held\n";
  for (int j = 0; j < p.step_count; ++j) {
    const PlanStep& s = p.step[j];
    std::ostringstream move;
    move << s.from_deg << " -> " << s.to_deg;
    char line[160];
    std::snprintf(line, sizeof line, "%-4d  %-5d  %-16s  %-13s  %-16s  %-16s  %s\n", j + 1, s.hinge + 1,
                  move.str().c_str(), mask_items(s.moving_blocks, 1).c_str(),
                  mask_items(s.magnets_released, 0).c_str(),
                  s.switches_confirm ? mask_items(s.switches_confirm, 0).c_str() : "none (no latch)",
                  mask_items(s.locks_held, 0).c_str());
    out << line;
  }
  out << "cost: " << p.swept_deg << " deg swept, " << int(p.step_count)
      << (p.step_count == 1 ? " move" : " moves") << '\n';
  if (p.goal_unlocked) {
    out << "note: no EM/LS set latches hinge(s) " << mask_items(p.goal_unlocked, 1) << " at the goal angle\n";
  }
  return kExitOk;
}

}  // namespace htetro::host
