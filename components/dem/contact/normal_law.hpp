#pragma once
// The interface every normal contact law implements: force from overlap, with the history a
// contact keeps. Overlap U > 0 means the circles interpenetrate; force > 0 is repulsive.
#include <string>

namespace mush::dem {

// History a normal law may keep on a contact (only the elastic-plastic law uses it).
struct NormalHistory {
    double residual_overlap = 0; // m, U_res of Fig. 2a: overlap at which the unloading line hits 0
};

class NormalLaw {
  public:
    virtual ~NormalLaw() = default;
    // Normal force (N) at overlap U (m); may update the history. U > 0 on entry.
    virtual double force(double overlap, NormalHistory& history) const = 0;
    // Elastic (loading/unloading) stiffness, N/m: sets the shear stiffness and the timestep.
    virtual double elastic_stiffness() const = 0;
    // Energy stored elastically at this overlap and history (J), for energy balances.
    virtual double elastic_energy(double overlap, const NormalHistory& history) const = 0;
    virtual std::string name() const = 0;
};

} // namespace mush::dem
