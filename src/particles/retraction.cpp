#include "particles/retraction.h"

namespace moldfill::particles {

double default_collocation_retraction(double /*radius_over_hx*/, int /*m*/) { return 0.0; }

}  // namespace moldfill::particles
