/* The compute floor of the plant FMU's step: the crane of crane/src/plant.rs
 * (Plant::step with DisturbanceModel::None) written in plain C, the same equations
 * in the same order of operations, so that the Rust plant and this function compute
 * the same numbers (a test in tests/src/c_floor.rs checks it, to 1e-12: GCC merges
 * sin and cos into one call of the C library's sincos, the plant calls the libm
 * crate's, and the two may differ in the last bit).
 *
 *   x_dd     = [F + d1 + m sin(theta) (L omega^2 + g cos(theta)) - cos(theta) d2 / L]
 *              / (M + m sin^2(theta))
 *   theta_dd = [d2 / (m L) - cos(theta) x_dd - g sin(theta)] / L
 *
 * d1, d2 are the external disturbances (held over the step; 0 in the nominal case).
 * Classical RK4 with n = ceil(h / h_max) equal sub-steps of length h / n.
 * Compiled with -O2 by tests/build.rs (the cc crate). The helpers are `static inline`:
 * without the hint GCC 12 at -O2 keeps `derivative` a call that returns its struct
 * through memory, and the step costs about twice as much (docs/performance.md). */
#include <math.h>

typedef struct {
  double x, v, theta, omega;
} crane_state;

typedef struct {
  double cart_mass, payload_mass, cable_length, gravity;
} crane_params;

static inline crane_state derivative(const crane_params *p, const crane_state *s,
                              double force, double d1, double d2) {
  double m = p->payload_mass, l = p->cable_length, g = p->gravity;
  double sn = sin(s->theta), cs = cos(s->theta);
  double inv_l = 1.0 / l, inv_ml = 1.0 / (m * l);
  double x_dd = (force + d1 + m * sn * (l * s->omega * s->omega + g * cs) -
                 cs * d2 * inv_l) /
                (p->cart_mass + m * sn * sn);
  double theta_dd = (d2 * inv_ml - cs * x_dd - g * sn) * inv_l;
  crane_state d = {s->v, x_dd, s->omega, theta_dd};
  return d;
}

static inline crane_state advanced(const crane_state *s, double k,
                            const crane_state *d) {
  crane_state r = {s->x + k * d->x, s->v + k * d->v, s->theta + k * d->theta,
                   s->omega + k * d->omega};
  return r;
}

static inline crane_state rk4(const crane_params *p, const crane_state *s,
                       double force, double d1, double d2, double dt) {
  crane_state k1 = derivative(p, s, force, d1, d2);
  crane_state a = advanced(s, 0.5 * dt, &k1);
  crane_state k2 = derivative(p, &a, force, d1, d2);
  a = advanced(s, 0.5 * dt, &k2);
  crane_state k3 = derivative(p, &a, force, d1, d2);
  a = advanced(s, dt, &k3);
  crane_state k4 = derivative(p, &a, force, d1, d2);
  crane_state r = {
      s->x + dt / 6.0 * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x),
      s->v + dt / 6.0 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v),
      s->theta +
          dt / 6.0 * (k1.theta + 2.0 * k2.theta + 2.0 * k3.theta + k4.theta),
      s->omega +
          dt / 6.0 * (k1.omega + 2.0 * k2.omega + 2.0 * k3.omega + k4.omega)};
  return r;
}

/* One step of length h with force held: the state advances in place. */
void crane_rk4_step(const crane_params *p, crane_state *s, double force,
                    double d1, double d2, double h, double h_max) {
  unsigned n = (unsigned)ceil(h / h_max);
  double dt = h / (double)n;
  crane_state y = *s;
  for (unsigned i = 0; i < n; i++) {
    y = rk4(p, &y, force, d1, d2, dt);
  }
  *s = y;
}
