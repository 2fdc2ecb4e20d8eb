// Measures of `moldfill analyze` that need no distance threshold of their own (docs/method.md,
// docs/paper-comparison.md "Threshold-free measures"), beside the findings of analysis.h:
//   first wall contacts   each particle's first step with its gap to a wall below the contact
//                         level (gap < c R, c the lubrication cutoff; particles/wall_contacts.h) and
//                         the near level (gap ≤ R: the centre within one diameter, the "near a
//                         wall" of analysis.h), past the buffer zone (x ≥ d), from wall_contacts.csv
//                         (every step) or, for runs without it, from particles.csv at the output
//                         times (a warning says so). Particles near a wall when injected (the near
//                         level at their injection time) are left out and counted.
//   deposit overlap       for consecutive sets k, k + 1: P(a set-k deposit lies downstream of a
//                         set-(k + 1) deposit) = P(X_k > X_{k+1}) + ½ P(X_k = X_{k+1}) over all
//                         pairs (ties count half: the common-language effect size of the
//                         Mann–Whitney U); 0 when every set-k deposit is nearer the gate, ½ when the
//                         two distributions are one. Deposits: the near-wall particles of the wall
//                         order at the analysis time (both walls pooled), and the first-contact x.
//   cumulative arrivals   the number of first events (each level) up to each output time, per set.
//   γ̇ ring phase          the phase θ0 of the 4th Fourier mode of γ̇ on the ring r = 1.5R (the 72
//                         samples of the maxima), after removing the least-squares background
//                         a + b cos θ + c sin θ (the mean and a uniform gradient across the
//                         particle; on the uniform ring these are orthogonal to mode 4); the maxima
//                         of cos 4(θ − θ0) are θ0 + 90° j; its distance to the nearest diagonal is
//                         |θ0 − 45°|. Chance levels are those of the sampling used.
//   paired displacement   with --compare: the same particle in both runs at the analysis time, paired
//                         by (set, slot in the injection pattern), the slot named by the particle's
//                         injection time and place (the same seed draws the same pattern in both
//                         fluids), never by id; x and y differences.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "rundata/RunData.h"

namespace moldfill::analysis {

/// P(a > b) + ½ P(a = b) over all pairs (a in A, b in B); NaN when either is empty.
double prob_greater(const std::vector<double>& a, const std::vector<double>& b);

/// The chance that an angle uniform over the directions lies within `window` degrees of the
/// nearest diagonal (45° + 90° k), for angles sampled every `step` degrees from 0 (0: continuous):
/// with step 5 and window 15: 7 of the 18 sample angles in [0, 90) = 38.9 %; continuous: window/45.
double chance_within_of_diagonal(double step, double window);
/// The expected distance to the nearest diagonal for the same sampling (22.5° for 5° and continuous).
double chance_mean_distance_to_diagonal(double step);

/// The 4th Fourier mode of n ring samples g_k at angles 2πk/n, background a + b cos θ + c sin θ
/// removed by least squares: θ0 in [0, 90) degrees (g ≈ … + A cos 4(θ − θ0)) and A.
struct FourthMode {
  double phase_deg = 0, amplitude = 0;
};
FourthMode fourth_mode(std::span<const double> g);

struct FirstContact {
  int id = 0, set = 0;
  std::string wall;
  double t = 0, t_after_injection = 0, x = 0, y = 0;
};
struct FirstContactSet {
  int set = 0;
  int n_particles = 0, n_events = 0, n_left_out_started_near_wall = 0;
  double x_mean = 0, x_median = 0, x_min = 0, x_max = 0;  ///< NaN: none
  double t_mean = 0, t_median = 0, t_min = 0;             ///< after the set's injection
};
struct FirstContacts {
  std::string level;                 ///< "contact" or "near"
  double gap_over_radius = 0;        ///< the level's threshold (c or 1)
  std::vector<FirstContact> events;  ///< per particle, the earliest of both walls, by t
  std::vector<FirstContactSet> per_set;
};

struct SetPairOverlap {
  int set = 0;  ///< the pair (set, set + 1)
  int n = 0, n_next = 0;
  double p_downstream = 0;  ///< NaN with an empty set
};
struct DepositOverlap {
  std::string deposits;  ///< "near_wall_at_analysis_time" or "first_contact_<level>"
  std::vector<SetPairOverlap> pairs;
  double mean_p_downstream = 0;  ///< over the pairs with both sets non-empty (NaN: none)
};

struct CumulativeArrivals {
  std::string level;
  std::vector<double> t;                   ///< output times up to the analysis time
  std::vector<int> sets;                   ///< set numbers of the rows
  std::vector<std::vector<int>> n_by_set;  ///< [set row][time]
  std::vector<int> n_total;
};

struct RingPhase {
  int n_particles = 0;
  double mean_distance_to_diagonal = 0, fraction_within_15 = 0;  ///< of the particles' θ0 (NaN: none)
  double chance_fraction_within_15 = 1.0 / 3, chance_mean_distance = 22.5;  ///< θ0 is continuous
  double mean_mode_phase = 0, mean_mode_distance_to_diagonal = 0;  ///< of the summed mode (∑ A e^{4iθ0})
  double resultant_length = 0;         ///< |mean of e^{4iθ0}| (0: no common phase, 1: one phase)
  double rayleigh_p = 0;               ///< Rayleigh's test of uniformity of 4θ0 (Zar's approximation)
  double mean_relative_amplitude = 0;  ///< mean of A / (ring mean γ̇)
};

struct PairedSet {
  int set = 0, n = 0;
  double dx_mean = 0, dy_mean = 0, distance_mean = 0, d_centre_distance_mean = 0;
};
struct PairedDisplacement {
  double t = 0;
  int n_paired = 0, n_only_one_run = 0;
  int n_id_shifted = 0;  ///< pairs whose ids differ (an injection skipped in one run only)
  /// particles (of either run) whose first row is not at their set's injection time ((set − 1) ×
  /// the injection interval): the output times miss the injections, so the first row is a place
  /// after some motion, which differs between fluids, and such a particle may not pair
  int n_first_row_not_at_injection = 0;
  double dx_mean = 0, dx_median = 0, dy_mean = 0, distance_mean = 0, distance_rms = 0;
  /// mean of |y − H/2| here minus in the other run (> 0: further from the centre line here)
  double d_centre_distance_mean = 0;
  std::vector<PairedSet> per_set;
};

/// The threshold-free findings of one run at the analysis time t.
struct Measures {
  std::string contacts_source;     ///< "wall_contacts.csv (every step)" or "particles.csv (output times)"
  double contacts_resolution = 0;  ///< the time step or the output interval
  std::vector<FirstContacts> first_contacts;  ///< contact, near
  std::vector<DepositOverlap> deposit_overlap;
  std::vector<CumulativeArrivals> cumulative_arrivals;  ///< contact, near
  std::vector<std::string> warnings;                    ///< the fallback to output times
};

/// The first events of both levels from d.wall_contacts, or from particles.csv when the run has
/// no such file (with a warning in Measures::warnings), up to t.
Measures threshold_free_measures(const rundata::RunData& d, double t);

/// The ring phase over ring samples (each a full ring of equally spaced samples from θ = 0).
RingPhase ring_phase(const std::vector<std::vector<double>>& rings);

/// The same particles of a and b at time t: paired by (set, slot), a slot named by the first row's
/// time and place (its injection; the CSV's digits, equal in two runs of the same seed), whatever
/// their ids.
PairedDisplacement paired_displacement(const rundata::RunData& a, const rundata::RunData& b, double t);

}  // namespace moldfill::analysis
