#pragma once
// Coulomb friction compensation, Eq. (25): while sliding, the surface's friction
// μ̂_k·N acts on the tool against its motion, split by the heading of
// motion (cos φ, sin φ); it is removed from the reading by adding it back along
// the motion. A departure from the paper's form (ERRATA's reading), which takes
// each component's sign from F_ex/F_ey: the two agree where sgn(F_ex) = −sgn(v_x)
// (friction dominates the tangential reading) and differ where another
// tangential force exceeds it: F = (1, 0, −4) N moving +x with μ̂ 0.5 reads +3 N
// of non-friction force here, −1 N by the paper's form. Only a pressing normal
// force rubs: N = max(0, −F_ez) (the paper's |F_ez|; they agree in contact), so
// a positive F_ez of inertia or noise in free space adds nothing. In static
// contact friction is negligible and nothing is compensated (Sec. 3.2).

#include "core/control/controller_config.hpp"
#include "core/control/types.hpp"

namespace hrcscan {

class FrictionCompensator {
 public:
  FrictionCompensator(const FrictionCompensationConfig& config, double mu_k) noexcept;

  /// \param[in] F_e_SS   external force after gravity/bias compensation (N, SS)
  /// \param[in] v_RE     tool velocity in RE (m/s); only x and y are used
  /// \return F'_e: the force with the friction estimate removed (z unchanged)
  Vec3 compensate(const Vec3& F_e_SS, const Vec3& v_RE) const noexcept;

  /// True when |v_xy| is above the static threshold.
  bool sliding(const Vec3& v_RE) const noexcept;

 private:
  FrictionCompensationConfig config_;
  double mu_k_;
};

}  // namespace hrcscan
