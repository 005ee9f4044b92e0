// One axisymmetric gimbal link on doubles (the equations are in closed_form.hpp).
#include "model/closed_form.hpp"

namespace cardan {

void closed_form_accelerations(const Model& model, const double* q, const double* qd, double* qdd) {
  detail::closed_form<double>(model, q, qd, qdd);
}

}  // namespace cardan
