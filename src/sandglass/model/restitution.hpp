#pragma once
// Damping factors from the coefficient of restitution.

namespace sg {

// gamma_n of contact/hertz.hpp for the clamped end-of-contact rule (F_c >= 0): solved once by
// bisection on the dimensionless single-contact equation x'' = -x^(3/2) - gamma_n sqrt(3/2)
// x^(1/4) x', integrated with RK4; the result holds for any impact speed, mass and stiffness.
// e in (0, 1]; e = 1 gives 0.
double normal_damping_for_restitution(double e);

// The restitution that the clamped rule gives for gamma_n (the forward problem).
double restitution_for_normal_damping(double gamma_n);

// gamma_t for the tangential dashpot: 2 sqrt(5/6) |beta|, beta = ln e / sqrt(ln^2 e + pi^2),
// the LIGGGHTS / EDEM convention (no tangential restitution is calibrated).
double tangential_damping_for_restitution(double e);

}  // namespace sg
