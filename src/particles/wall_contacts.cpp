#include "particles/wall_contacts.h"

namespace moldfill::particles {

const char* wall_name(Wall w) { return w == Wall::bottom ? "bottom" : "top"; }

const char* contact_level_name(ContactLevel l) { return l == ContactLevel::contact ? "contact" : "near"; }

std::vector<WallContactEvent> FirstWallContacts::update(const ParticleSet& p, double height) {
  std::vector<WallContactEvent> out;
  for (int i = 0; i < p.size(); ++i) {
    const double R = p.radius[i];
    for (const Wall w : {Wall::bottom, Wall::top}) {
      const double gap = wall_gap(w, p.y[i], R, height);
      for (const ContactLevel l : {ContactLevel::contact, ContactLevel::near}) {
        if (!at_level(l, gap, R, c_) ||
            !seen_.insert({p.id[i], static_cast<int>(w), static_cast<int>(l)}).second)
          continue;
        out.push_back({p.id[i], p.set[i], w, l, p.x[i], p.y[i], gap, level_threshold(l, R, c_)});
      }
    }
  }
  return out;
}

}  // namespace moldfill::particles
