#pragma once
// Direct shear analysis: the shear curve from the wall forces of a run, its peak and residual
// strengths, the Mohr-Coulomb line through several runs and the inertial number. Pure functions
// on plain data, so they are tested on synthetic curves with exact answers.
#include <string>
#include <utility>
#include <vector>

namespace sg::scenario {

// One record of the walls of a split shear box (walls.csv rows of one time, already summed):
// forces of the particles ON the walls (N), reference points (m).
struct ShearBoxRecord {
  double time = 0.0;
  double upper_fx = 0.0, upper_fz = 0.0;  // the upper half of the box (all its walls)
  double lid_fx = 0.0, lid_fz = 0.0;      // the servo lid
  double upper_x = 0.0;                   // x of the upper half's reference point
  double lid_z = 0.0;                     // z of the lid's plane (motion + servo offset)
};

// What stays fixed in a run: the nominal shear area L x W, the weight of the particles above the
// shear plane when shearing starts, the particles' volume, the floor height.
struct ShearBoxConstants {
  double area = 0.0;              // m^2
  double upper_weight = 0.0;      // N
  double particle_volume = 0.0;   // m^3
  double floor_z = 0.0;           // m
  double shear_start_time = 0.0;  // s: records before it are the consolidation
};

struct ShearSample {
  double time = 0.0;
  double displacement = 0.0;           // m, upper half's x travel since the shear started
  double shear_stress = 0.0;           // Pa
  double normal_stress = 0.0;          // Pa, on the shear plane
  double vertical_displacement = 0.0;  // m, lid travel up since the shear started (dilation > 0)
  double packing_fraction = 0.0;       // particle volume / (L W (lid z - floor z))
};

// The shear stress is the horizontal force the drive must apply to the upper half (box and lid,
// which moves with it) over the nominal area: tau = -(upper_fx + lid_fx) / A. The normal stress
// on the shear plane comes from the vertical balance of the particles above it:
// sigma = (lid_fz + upper_fz + W_upper) / A (lid_fz > 0 is the lid's push, upper_fz < 0 the box
// walls carrying part of the weight by friction). Records before the shear start are left out.
std::vector<ShearSample> shear_curve(const std::vector<ShearBoxRecord>& records,
                                     const ShearBoxConstants& k);

struct ShearStrength {
  double peak = 0.0;                // Pa: largest smoothed shear stress
  double peak_displacement = 0.0;   // m where it occurs
  double peak_normal_stress = 0.0;  // Pa: mean normal stress in the smoothing window there
  double residual = 0.0;            // Pa: mean shear stress over the residual window
  double residual_normal_stress = 0.0;
  double residual_std = 0.0;  // Pa: standard deviation of the stress in that window
  int residual_samples = 0;
};

// Peak: the largest value of the shear stress after a centred moving average over
// `smoothing` (m of displacement; 0: no smoothing). Residual: the mean over the samples whose
// displacement is at least (1 - residual_fraction) x the largest displacement.
// Throws std::invalid_argument on fewer than 3 samples.
ShearStrength shear_strength(const std::vector<ShearSample>& curve, double smoothing,
                             double residual_fraction);

struct MohrCoulomb {
  double cohesion = 0.0;        // Pa: intercept c
  double friction_angle = 0.0;  // rad: atan(slope)
  double r2 = 0.0;              // coefficient of determination (1 for two points)
};

// Least-squares line tau = c + sigma tan(phi) through (sigma_i, tau_i); needs at least two
// distinct normal stresses (std::invalid_argument otherwise).
MohrCoulomb mohr_coulomb_fit(const std::vector<double>& sigma, const std::vector<double>& tau);

// The completed shear runs of one packing (loose, dense), in normal-stress order.
struct PackingStrengths {
  std::string packing;
  std::vector<ShearStrength> runs;
};

// The Mohr-Coulomb results of a direct shear's summary.json: for each packing with runs at two
// normal stresses or more (in the order given), a line through its peaks (at the peak's normal
// stress) and one through its residuals: PACKING_peak_friction_angle_deg,
// PACKING_residual_friction_angle_deg, PACKING_cohesion_pa, PACKING_residual_cohesion_pa,
// PACKING_peak_fit_r2, PACKING_residual_fit_r2; and the first such packing's first four under
// the contract's names (peak_friction_angle_deg, residual_friction_angle_deg, cohesion_pa,
// residual_cohesion_pa). Empty when no packing has two runs.
std::vector<std::pair<std::string, double>> mohr_coulomb_results(
    const std::vector<PackingStrengths>& packings);

// Inertial number I = gamma_dot d sqrt(rho / sigma) with gamma_dot = v / band, the shear rate
// in a band of the given thickness.
double inertial_number(double speed, double band, double diameter, double density, double sigma);

// shear.csv: header and one row per sample.
std::string shear_csv(const std::vector<ShearSample>& curve);

}  // namespace sg::scenario
