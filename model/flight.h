// The ballistic flight of eq. (2): between liftoff and the next touchdown the mass falls freely,
// x'' = g_x, y'' = g_y, with gravity (g_x, g_y) = (-sin G, -cos G) in the ground's frame.
// Thread safety: pure functions.
#ifndef GAITOPT_MODEL_FLIGHT_H_
#define GAITOPT_MODEL_FLIGHT_H_

#include <array>

namespace gaitopt {

// The state (x, y, xdot, ydot) after a flight of `flight_time` from `liftoff`, in closed form:
// r + v t + g t^2 / 2, v + g t. Its derivative in t is (xdot + g_x t, ydot + g_y t, g_x, g_y).
inline std::array<double, 4> BallisticFlight(const double liftoff[4], double flight_time, double gravity_x,
                                             double gravity_y) {
  const double t = flight_time;
  return {liftoff[0] + liftoff[2] * t + 0.5 * gravity_x * t * t,
          liftoff[1] + liftoff[3] * t + 0.5 * gravity_y * t * t, liftoff[2] + gravity_x * t,
          liftoff[3] + gravity_y * t};
}

}  // namespace gaitopt

#endif  // GAITOPT_MODEL_FLIGHT_H_
