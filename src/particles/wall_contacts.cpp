#include "particles/wall_contacts.h"

namespace moldfill::particles {

const char* wall_name(Wall w) { return w == Wall::bottom ? "bottom" : "top"; }

const char* contact_level_name(ContactLevel l) { return l == ContactLevel::contact ? "contact" : "near"; }

std::vector<WallContactEvent> FirstWallContacts::update(const ParticleSet& p, double height) {
  std::vector<WallContactEvent> out;
  for (int i = 0; i < p.size(); ++i) {
    const double R = p.radius[i];
    for (const Wall w : {Wall::bottom, Wall::top}) {
      const double gap = w == Wall::bottom ? p.y[i] - R : height - p.y[i] - R;
      for (const ContactLevel l : {ContactLevel::contact, ContactLevel::near}) {
        const double threshold = l == ContactLevel::contact ? c_ * R : R;
        const bool holds = l == ContactLevel::contact ? gap < threshold : gap <= threshold;
        if (!holds || !seen_.insert({p.id[i], static_cast<int>(w), static_cast<int>(l)}).second) continue;
        out.push_back({p.id[i], p.set[i], w, l, p.x[i], p.y[i], gap, threshold});
      }
    }
  }
  return out;
}

}  // namespace moldfill::particles
