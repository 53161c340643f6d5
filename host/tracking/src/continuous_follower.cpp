#include "htetro_host/continuous_follower.hpp"

#include <algorithm>
#include <cmath>

namespace htetro::host {

namespace sm = htetro::sm;

namespace {

struct Vertex {
  double x, y, theta;
  size_t reached;  ///< waypoints reached once the path passes this vertex
};

double dist(const Vertex& a, const Vertex& b) {
  return std::hypot(b.x - a.x, b.y - a.y);
}

/// Deflection at b of the polygon a -> b -> c [rad], signed CCW.
double deflection(const Vertex& a, const Vertex& b, const Vertex& c) {
  const double in = std::atan2(b.y - a.y, b.x - a.x), out = std::atan2(c.y - b.y, c.x - b.x);
  return sm::wrap_pi(out - in);
}

/// Appends samples of a straight piece from (x0, y0) to (x1, y1), its first
/// point excluded when samples already exist.
void add_line(std::vector<ContinuousFollower::Sample>& out, double x0, double y0, double x1, double y1) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  // Nothing for a piece shorter than a micrometre (two arcs meeting at one
  // point leave a rounding-error gap: a sample there has ds ~ 1e-17 m).
  if (len < 1e-6) return;
  const double psi = std::atan2(y1 - y0, x1 - x0);
  const double s0 = out.empty() ? 0.0 : out.back().s;
  const int n = std::max(1, static_cast<int>(std::ceil(len / kSampleStep)));
  for (int k = out.empty() ? 0 : 1; k <= n; ++k) {
    const double u = static_cast<double>(k) / n;
    ContinuousFollower::Sample p;
    p.s = s0 + u * len;
    p.x = x0 + u * (x1 - x0);
    p.y = y0 + u * (y1 - y0);
    p.psi = psi;
    out.push_back(p);
  }
}

/// Appends an arc from the last sample, radius r, turning by phi (signed).
void add_arc(std::vector<ContinuousFollower::Sample>& out, double r, double phi) {
  const ContinuousFollower::Sample a = out.back();
  const double sigma = phi >= 0.0 ? 1.0 : -1.0;
  const double cx = a.x - sigma * r * std::sin(a.psi), cy = a.y + sigma * r * std::cos(a.psi);
  const double len = r * std::fabs(phi);
  const int n = std::max(1, static_cast<int>(std::ceil(len / kSampleStep)));
  for (int k = 1; k <= n; ++k) {
    const double u = static_cast<double>(k) / n;
    ContinuousFollower::Sample p;
    p.s = a.s + u * len;
    p.psi = a.psi + u * phi;
    p.x = cx + sigma * r * std::sin(p.psi);
    p.y = cy - sigma * r * std::cos(p.psi);
    p.kappa = sigma / r;
    out.push_back(p);
  }
  out[out.size() - static_cast<size_t>(n) - 1].kappa = out[out.size() - static_cast<size_t>(n)].kappa;
}

}  // namespace

ContinuousFollower::ContinuousFollower(const Course& course, const Pose2& start, htetro::Shape shape,
                                       const htetro::RobotParams<double>& params, const TrackerConfig& config)
    : FollowerBase(start, config, config.align_tolerance),
      params_(params),
      geometry_(htetro::shape_geometry<double>(shape, params.block_side)),
      config_(config) {
  waypoint_count_ = course.waypoints.size();
  course_ = course;
  goal_ = start;
  segment_.a = segment_.b = {{start.x, start.y, start.theta}};
  plan(course, start, 0);
  if (legs_.empty()) phase_ = TrackerPhase::Done;
}

void ContinuousFollower::plan(const Course& course, const Pose2& start, size_t first) {
  std::vector<Vertex> pts{{start.x, start.y, start.theta, first}};
  for (size_t k = first; k < course.waypoints.size(); ++k) {
    const Waypoint& w = course.waypoints[k];
    pts.push_back({w.x, w.y, w.theta, k + 1});
  }
  if (pts.size() < 2) return;
  goal_ = {pts.back().x, pts.back().y, pts.back().theta};
  // Split into runs (polygons without a cusp) and spins.
  std::vector<std::vector<Vertex>> runs;  // a spin is a run of two vertices at one place
  std::vector<Vertex> cur{pts[0]};
  auto close = [&]() {
    if (cur.size() >= 2) runs.push_back(cur);
    cur = {cur.back()};
  };
  for (size_t k = 1; k < pts.size(); ++k) {
    if (dist(pts[k - 1], pts[k]) < kMinSectionLength) {
      close();
      runs.push_back({cur.back(), pts[k]});
      cur = {pts[k]};
      continue;
    }
    cur.push_back(pts[k]);
    const bool cusp = k + 1 < pts.size() && dist(pts[k], pts[k + 1]) >= kMinSectionLength &&
                      std::fabs(deflection(pts[k - 1], pts[k], pts[k + 1])) > kCuspDeflection;
    // A waypoint with a shape column: the robot stops ON it to transform
    // (restart_from then plans the rest from where the new centroid is).
    const bool transform_here = k + 1 < pts.size() && course.waypoints[pts[k].reached - 1].has_shape;
    if (cusp || transform_here) close();
  }
  close();

  for (const std::vector<Vertex>& run : runs) {
    Leg leg;
    if (dist(run[0], run[1]) < kMinSectionLength) {
      leg.spin = true;
      leg.at = {run[1].x, run[1].y, run[0].theta};
      leg.turn = sm::wrap_pi(run[1].theta - run[0].theta);
      const double a = std::fabs(leg.turn);
      if (a > 0.0) leg.spin_profile = Trapezoid(a, config_.yaw_rate_max, config_.yaw_accel_max);
      leg.marks.emplace_back(leg.duration(), run[1].reached);
      legs_.push_back(leg);
      continue;
    }
    // The path: lines and corner arcs; heading marks at the arcs' midpoints.
    std::vector<Sample>& p = leg.path;
    std::vector<std::pair<double, double>> heading_marks{{0.0, run[0].theta}};  // (s, theta)
    std::vector<std::pair<double, size_t>> s_marks;                             // (s, reached)
    double cx = run[0].x, cy = run[0].y;
    for (size_t k = 1; k + 1 < run.size(); ++k) {
      const double phi = deflection(run[k - 1], run[k], run[k + 1]);
      const double half_short = 0.5 * std::min(dist(run[k - 1], run[k]), dist(run[k], run[k + 1]));
      const double tan_half = std::tan(0.5 * std::fabs(phi));
      double r = 0.0;
      if (tan_half > 1e-9) {
        r = std::min(config_.corner_radius, half_short / tan_half);
        const double cut_per_radius = 1.0 / std::cos(0.5 * std::fabs(phi)) - 1.0;
        r = std::min(r, config_.corner_tolerance / cut_per_radius);
      }
      const double tl = r * tan_half;  // tangent length
      const double ux = (run[k].x - run[k - 1].x) / dist(run[k - 1], run[k]);
      const double uy = (run[k].y - run[k - 1].y) / dist(run[k - 1], run[k]);
      add_line(p, cx, cy, run[k].x - tl * ux, run[k].y - tl * uy);
      const double s_in = p.back().s;
      if (r > 0.0) {
        add_arc(p, r, phi);
        corner_cut_ = std::max(corner_cut_, r * (1.0 / std::cos(0.5 * phi) - 1.0));
      }
      const double s_mid = 0.5 * (s_in + p.back().s);
      heading_marks.emplace_back(s_mid, run[k].theta);
      s_marks.emplace_back(s_mid, run[k].reached);
      cx = p.back().x;
      cy = p.back().y;
    }
    add_line(p, cx, cy, run.back().x, run.back().y);
    heading_marks.emplace_back(p.back().s, run.back().theta);
    s_marks.emplace_back(p.back().s, run.back().reached);
    // Heading: smoothstep between the marks.
    size_t m = 0;
    for (Sample& q : p) {
      while (m + 2 < heading_marks.size() && q.s > heading_marks[m + 1].first) ++m;
      const double s0 = heading_marks[m].first, s1 = heading_marks[m + 1].first;
      const double turn = sm::wrap_pi(heading_marks[m + 1].second - heading_marks[m].second);
      const double span = std::max(s1 - s0, 1e-9);
      const double u = std::clamp((q.s - s0) / span, 0.0, 1.0);
      q.theta = sm::wrap_pi(heading_marks[m].second + turn * u * u * (3.0 - 2.0 * u));
      q.dtheta_ds = turn * 6.0 * u * (1.0 - u) / span;
    }
    time_parameterise(leg);
    size_t j = 0;
    for (const auto& sm_ : s_marks) {
      while (j + 1 < p.size() && p[j].s < sm_.first - 1e-9) ++j;
      leg.marks.emplace_back(p[j].t, sm_.second);
    }
    legs_.push_back(leg);
  }
}

void ContinuousFollower::time_parameterise(Leg& leg) const {
  std::vector<Sample>& p = leg.path;
  const size_t n = p.size();
  // Module steering directions in the body along the path.
  std::vector<std::array<double, 4>> beta(n);
  std::vector<std::array<double, 4>> speed_factor(n);  // |u_i|: module speed per unit centroid speed
  for (size_t j = 0; j < n; ++j) {
    const double g = p[j].psi - p[j].theta;
    for (size_t i = 0; i < 4; ++i) {
      const htetro::Vec2<double> r = geometry_.axis[i];
      const double ux = std::cos(g) - p[j].dtheta_ds * r.y, uy = std::sin(g) + p[j].dtheta_ds * r.x;
      beta[j][i] = std::atan2(uy, ux);
      speed_factor[j][i] = std::hypot(ux, uy);
    }
  }
  const double steer = config_.limit_margin * params_.steer_rate_max;
  const double wheel = config_.limit_margin * params_.wheel_rate_max * params_.wheel_radius;
  constexpr size_t kWindow = 5;  // d beta / ds over +-1 cm
  for (size_t j = 0; j < n; ++j) {
    double v = continuous_cruise_speed(config_, params_.wheel_rate_max, params_.wheel_radius);
    if (std::fabs(p[j].kappa) > 0.0)
      v = std::min(v, std::sqrt(config_.lateral_accel_max / std::fabs(p[j].kappa)));
    if (std::fabs(p[j].dtheta_ds) > 0.0) v = std::min(v, config_.yaw_rate_max / std::fabs(p[j].dtheta_ds));
    const size_t j0 = j >= kWindow ? j - kWindow : 0, j1 = std::min(n - 1, j + kWindow);
    const double ds = p[j1].s - p[j0].s;
    for (size_t i = 0; i < 4 && ds > 0.0; ++i) {
      // Worst step in the window (a module may reverse: mod pi).
      double rate = 0.0;
      for (size_t k = j0; k < j1; ++k) {
        if (p[k + 1].s - p[k].s < 1e-9) continue;
        rate =
            std::max(rate, std::fabs(sm::wrap_half_pi(beta[k + 1][i] - beta[k][i])) / (p[k + 1].s - p[k].s));
      }
      if (rate > 0.0) v = std::min(v, steer / rate);
      v = std::min(v, wheel / (speed_factor[j][i] + params_.wheel_to_centre * rate));
    }
    p[j].v = v;
  }
  p.front().v = p.back().v = 0.0;
  for (size_t j = 1; j < n; ++j) {
    p[j].v = std::min(p[j].v,
                      std::sqrt(p[j - 1].v * p[j - 1].v + 2.0 * config_.accel_max * (p[j].s - p[j - 1].s)));
  }
  for (size_t j = n - 1; j-- > 0;) {
    p[j].v = std::min(p[j].v,
                      std::sqrt(p[j + 1].v * p[j + 1].v + 2.0 * config_.accel_max * (p[j + 1].s - p[j].s)));
  }
  p.front().t = 0.0;
  for (size_t j = 1; j < n; ++j) {
    const double vm = p[j].v + p[j - 1].v;
    p[j].t = p[j - 1].t + (vm > 0.0 ? 2.0 * (p[j].s - p[j - 1].s) / vm : 0.0);
  }
}

double ContinuousFollower::planned_time() const {
  double t = 0.0;
  for (const Leg& l : legs_) t += l.duration();
  return t;
}

size_t ContinuousFollower::waypoint_index() const {
  if (phase_ == TrackerPhase::Done) return waypoint_count_;
  size_t reached = first_;
  for (size_t l = 0; l < leg_; ++l) reached = std::max(reached, legs_[l].marks.back().second);
  if (phase_ == TrackerPhase::Track || phase_ == TrackerPhase::Settle) {
    for (const auto& m : legs_[leg_].marks) {
      if (phase_ == TrackerPhase::Settle || m.first <= leg_time_) reached = std::max(reached, m.second);
    }
  }
  return std::min(reached, waypoint_count_ > 0 ? waypoint_count_ - 1 : 0);
}

Reference ContinuousFollower::leg_reference(const Leg& leg, double t) const {
  Reference r;
  if (leg.spin) {
    const ProfilePoint q = leg.spin_profile.at(t);
    const double sign = leg.turn >= 0.0 ? 1.0 : -1.0;
    r.x = leg.at.x;
    r.y = leg.at.y;
    r.theta = sm::wrap_pi(leg.at.theta + sign * q.position);
    r.omega = sign * q.speed;
    return r;
  }
  const std::vector<Sample>& p = leg.path;
  const Sample* a = &p.back();
  const Sample* b = &p.back();
  double u = 0.0;
  if (t <= 0.0) {
    a = b = &p.front();
  } else if (t < p.back().t) {
    const auto it =
        std::upper_bound(p.begin(), p.end(), t, [](double tt, const Sample& q) { return tt < q.t; });
    b = &*it;
    a = &*(it - 1);
    u = (b->t > a->t) ? (t - a->t) / (b->t - a->t) : 0.0;
  }
  const double v = a->v + u * (b->v - a->v);
  r.x = a->x + u * (b->x - a->x);
  r.y = a->y + u * (b->y - a->y);
  r.theta = sm::wrap_pi(a->theta + u * sm::wrap_pi(b->theta - a->theta));
  const double psi = a->psi + u * sm::wrap_pi(b->psi - a->psi);
  r.vx = v * std::cos(psi);
  r.vy = v * std::sin(psi);
  r.omega = v * (a->dtheta_ds + u * (b->dtheta_ds - a->dtheta_ds));
  return r;
}

Reference ContinuousFollower::reference(double now) const {
  if (phase_ == TrackerPhase::Done || leg_ >= legs_.size()) {
    Reference r;
    r.x = goal_.x;
    r.y = goal_.y;
    r.theta = goal_.theta;
    return r;
  }
  const Leg& leg = legs_[leg_];
  if (phase_ == TrackerPhase::Align) return leg_reference(leg, 0.0);
  if (phase_ == TrackerPhase::Settle) return leg_reference(leg, leg.duration());
  return leg_reference(leg, now - phase_start_);
}

htetro::BodyTwist<double> ContinuousFollower::leg_creep(const Leg& leg, double theta) const {
  if (leg.spin) return creep_twist({0.0, 0.0, leg.turn >= 0.0 ? 1.0 : -1.0}, geometry_, config_.align_speed);
  // The first direction with any motion (the path starts at v = 0).
  const Sample& q = leg.path.size() > 1 ? leg.path[1] : leg.path.front();
  const htetro::Vec2<double> d =
      htetro::world_to_body(htetro::Vec2<double>{std::cos(q.psi), std::sin(q.psi)}, theta);
  return creep_twist({d.x, d.y, q.dtheta_ds}, geometry_, config_.align_speed);
}

void ContinuousFollower::update_segment(const Pose2& p, double t) {
  const Leg& leg = legs_[leg_];
  if (leg.spin) {
    segment_.a = segment_.b = {{leg.at.x, leg.at.y, leg.at.theta}};
    return;
  }
  // The sample nearest p within +-0.3 m of arc length of the reference.
  const std::vector<Sample>& path = leg.path;
  const auto it =
      std::upper_bound(path.begin(), path.end(), t, [](double tt, const Sample& q) { return tt < q.t; });
  const size_t ref = std::min(path.size() - 1, static_cast<size_t>(it - path.begin()));
  const double s_ref = path[ref].s;
  size_t best = ref;
  double best_d = 1e300;
  for (size_t j = ref; j-- > 0 && path[j].s > s_ref - 0.3;) {
    const double d = std::hypot(path[j].x - p.x, path[j].y - p.y);
    if (d < best_d) best_d = d, best = j;
  }
  for (size_t j = ref; j < path.size() && path[j].s < s_ref + 0.3; ++j) {
    const double d = std::hypot(path[j].x - p.x, path[j].y - p.y);
    if (d < best_d) best_d = d, best = j;
  }
  const Sample& q = path[best];
  const double c = std::cos(q.psi), s = std::sin(q.psi);
  // The tangent line, cut where the path ends (the cross-track error is then
  // the distance to the end point, as on the segment tracker's segment).
  const double back = std::min(0.5, q.s), ahead = std::min(0.5, path.back().s - q.s);
  segment_.a = {{q.x - back * c, q.y - back * s, q.theta}};
  segment_.b = {{q.x + ahead * c, q.y + ahead * s, q.theta}};
}

htetro::BodyTwist<double> ContinuousFollower::on_pose(const PoseMeasurement& pose, double now,
                                                      const ModuleTelemetry* telemetry) {
  const Pose2& est = update_estimate(pose, now, telemetry, config_);
  htetro::BodyTwist<double> out{0.0, 0.0, 0.0};
  if (phase_ == TrackerPhase::Track && now - phase_start_ >= legs_[leg_].duration()) {
    phase_start_ = now;
    if (leg_ + 1 < legs_.size()) {
      ++leg_;
      phase_ = TrackerPhase::Align;
    } else {
      phase_ = TrackerPhase::Settle;
    }
  }
  if (phase_ == TrackerPhase::Settle) {
    const double e = std::hypot(goal_.x - est.x, goal_.y - est.y);
    if (e < config_.position_tolerance &&
        std::fabs(sm::wrap_pi(goal_.theta - est.theta)) < config_.heading_tolerance) {
      phase_ = TrackerPhase::Done;
    }
  }
  leg_time_ = phase_ == TrackerPhase::Track    ? now - phase_start_
              : phase_ == TrackerPhase::Settle ? legs_[leg_].duration()
                                               : 0.0;
  if (phase_ != TrackerPhase::Done) update_segment(est, leg_time_);
  if (phase_ == TrackerPhase::Align) {
    out = leg_creep(legs_[leg_], est.theta);
  } else if (phase_ != TrackerPhase::Done) {
    Reference r = reference(now);
    if (phase_ == TrackerPhase::Track && params_.steer_kp > 0.0) {
      // Steering lead: the modules follow their targets about 1 / steer_kp
      // late, so the feed-forward velocity is the reference's that much ahead.
      const Reference ahead = leg_reference(legs_[leg_], leg_time_ + 1.0 / params_.steer_kp);
      r.vx = ahead.vx;
      r.vy = ahead.vy;
      r.omega = ahead.omega;
    }
    out = layer1_command(r, est, phase_ == TrackerPhase::Settle, config_, params_).twist;
  }
  pose_.sent(now, out);
  return out;
}

void ContinuousFollower::restart_from(const Pose2& pose, double now, htetro::Shape shape) {
  geometry_ = htetro::shape_geometry<double>(shape, params_.block_side);
  pose_ = PosePredictor(pose, config_);
  // The centroid moved with the geometry: a new path from where it is now
  // through the waypoints not yet reached (the new shape's limits), starting
  // with Align.
  const size_t first = phase_ == TrackerPhase::Done ? waypoint_count_ : waypoint_index();
  legs_.clear();
  leg_ = 0;
  leg_time_ = 0.0;
  first_ = first;
  plan(course_, pose, first);
  phase_start_ = now;
  phase_ = legs_.empty() ? TrackerPhase::Done : TrackerPhase::Align;
  if (!legs_.empty()) update_segment(pose, 0.0);
}

}  // namespace htetro::host
