#pragma once
// The social-force model of walking people (Helbing & Molnar 1995) as pure functions over
// plain structs: the simulator integrates it every physics step, the tests call it alone.
//
// A social person i at x_i with velocity v_i accelerates by
//   (v0 e_i - v_i) / tau                                      toward its next waypoint
// + sum_j w(phi_ij) A exp((r_ij - d_ij) / B) (n_ij + s max(0, cos phi_ij) t_i)
//                                                            from people and the robot
// + sum_W A_W exp(-g_iW / B_W) n_iW                          from walls and static obstacles
// with d_ij the centre distance, r_ij the sum of radii, n_ij the unit vector from j to i,
// phi_ij the angle between e_i and the direction to j, w(phi) = lambda + (1 - lambda)
// (1 + cos phi) / 2 (Helbing's anisotropy), t_i the unit vector to the right of e_i (the
// side bias s makes an exact head-on meeting resolve by both keeping right, where pure
// repulsion along the line of centres would stall them face to face), g_iW the gap between
// the disc and the static surface and n_iW the unit normal from that surface to x_i.

#include <cstddef>
#include <vector>

#include "activeslam/common/pose2.hpp"
#include "activeslam/sim/world_spec.hpp"

namespace activeslam::sim {

/// Gap below which a social person may not move toward a static surface, m: the step's
/// velocity is trimmed so that the gap stays at least this (or does not shrink when less).
constexpr double kSocialWallSkin_m = 0.005;

/// A disc a social person reacts to: another person or the robot.
struct SocialAgent {
  Vec2 position;
  Vec2 velocity;
  double radius_m = 0.25;
  bool is_robot = false;
};

/// A static surface as the person sees it: the gap between its disc and the surface, and
/// the unit normal from the surface's nearest point toward the person's centre ({0, 0}
/// when the centre lies inside the shape, which then exerts nothing). `off_route`: the
/// person's disc, walking straight to its waypoint, passes the surface with room to spare (a
/// door's jambs as it walks through the door); such a surface steers it sideways but never
/// holds it back.
struct StaticGap {
  double distance_m = 0.0;
  Vec2 normal;
  bool off_route = false;
};

/// The person's waypoints in the order it walks them, one period: 0, 1, ..., n-1, n-2, ..., 1
/// for ping-pong, 0, ..., n-1 for loop (after n-1 comes 0 again), {p0} for a single point.
std::vector<Vec2> waypoint_cycle(const ObstacleSpec& person);

/// Index into waypoint_cycle of the waypoint a person starting start_offset_m along its path
/// (where person_position_at puts it at t = 0) walks toward first.
std::size_t first_waypoint(const ObstacleSpec& person);

/// Acceleration of `self`, m/s², walking toward `waypoint` at preferred speed
/// `desired_speed_mps`, among `others` (never `self`) and the static surfaces `statics`.
Vec2 social_acceleration(const SocialForceParams& params, const SocialAgent& self,
                         double desired_speed_mps, const Vec2& waypoint,
                         const std::vector<SocialAgent>& others,
                         const std::vector<StaticGap>& statics);

/// The velocity for the next step of h_s seconds: v + h_s a, capped at max_speed_factor *
/// desired_speed_mps, less any part that would bring the disc within kSocialWallSkin_m of a
/// static surface during the step. Static shapes are convex, so their gap grows at least
/// linearly along the step and the linear bound is safe; when the surfaces' constraints
/// cannot all be met (a tight corner), the person stands still.
Vec2 social_velocity_step(const SocialForceParams& params, const Vec2& velocity,
                          const Vec2& acceleration, double desired_speed_mps, double h_s,
                          const std::vector<StaticGap>& statics);

}  // namespace activeslam::sim
