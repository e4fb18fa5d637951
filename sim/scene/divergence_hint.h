// What to tell a user whose run diverged: the scene values that most likely made physics blow up
// (those far from their defaults in the direction that makes a step unstable), each with the key
// to change, and what to try when none is (docs/physics.md, "Divergence").
#pragma once

#include <string>

#include "sim/scene/scene.h"

namespace bunnysim {

/// A sentence to append to a divergence error for `scene`: "likely cause: physics.gravity_m_s2
/// is 20.4x standard gravity; ..." naming each suspicious key, or the generic advice when no value
/// stands out.
std::string divergence_hint(const Scene& scene);

}  // namespace bunnysim
