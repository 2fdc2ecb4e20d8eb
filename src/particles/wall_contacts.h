// First wall contacts, detected at every step (docs/method.md §5, wall_contacts.csv).
//
// A particle's gap to a wall is δ = y − R (bottom, y = 0) or H − y − R (top, y = H). Two levels:
//   contact  δ < c R, c the lubrication cutoff of the case (particles.lubrication.cutoff; the
//            default 0.5 when lubrication is off): the gap below which the contact model of
//            docs/method.md "Unresolved gaps" acts, i.e. the gap the rows no longer resolve;
//   near     δ ≤ R (the centre within one diameter of the wall): the analysis's "near a wall".
// Each (particle, wall, level) is reported once, at the first step where it holds; the detector
// remembers what it has reported (a restart rebuilds that from the file, io/output_writer.cpp).
#pragma once

#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "particles/ParticleSet.h"

namespace moldfill::particles {

enum class Wall { bottom = 0, top = 1 };
enum class ContactLevel { contact = 0, near = 1 };

const char* wall_name(Wall w);
const char* contact_level_name(ContactLevel l);

/// δ = y − R at the bottom wall (y = 0), H − y − R at the top (y = H).
inline double wall_gap(Wall w, double y, double radius, double height) {
  return w == Wall::bottom ? y - radius : height - y - radius;
}
/// The level's gap threshold for a particle of this radius: c R (contact) or R (near).
inline double level_threshold(ContactLevel l, double radius, double contact_fraction) {
  return l == ContactLevel::contact ? contact_fraction * radius : radius;
}
/// Whether a gap is at the level: δ < c R (contact), δ ≤ R (near).
inline bool at_level(ContactLevel l, double gap, double radius, double contact_fraction) {
  const double threshold = level_threshold(l, radius, contact_fraction);
  return l == ContactLevel::contact ? gap < threshold : gap <= threshold;
}

struct WallContactEvent {
  int id = 0, set = 0;
  Wall wall = Wall::bottom;
  ContactLevel level = ContactLevel::contact;
  double x = 0, y = 0;
  double gap = 0;        ///< δ at the step
  double threshold = 0;  ///< the level's gap threshold for this particle (c R or R)
};

class FirstWallContacts {
 public:
  /// @param contact_fraction  c: contact when δ < c R
  explicit FirstWallContacts(double contact_fraction) : c_(contact_fraction) {}

  /// The events of this configuration not reported before (in particle order, bottom before top,
  /// contact before near), now remembered.
  std::vector<WallContactEvent> update(const ParticleSet& p, double height);

  /// Remember an event reported before (a restart).
  void mark(int id, Wall w, ContactLevel l) { seen_.insert({id, static_cast<int>(w), static_cast<int>(l)}); }
  double contact_fraction() const { return c_; }

 private:
  double c_;
  std::set<std::tuple<int, int, int>> seen_;
};

}  // namespace moldfill::particles
