#include "track/beam_element.h"

namespace wt {

HermiteShape EvaluateHermite(double xi, double length) {
  const double xi2 = xi * xi, xi3 = xi2 * xi;
  HermiteShape s;
  s.value << 1 - 3 * xi2 + 2 * xi3, length * (xi - 2 * xi2 + xi3), 3 * xi2 - 2 * xi3,
      length * (-xi2 + xi3);
  s.slope << (-6 * xi + 6 * xi2) / length, 1 - 4 * xi + 3 * xi2, (6 * xi - 6 * xi2) / length,
      -2 * xi + 3 * xi2;
  return s;
}

Eigen::Matrix4d BendingStiffness(double bending_stiffness, double length) {
  const double l = length, l2 = l * l;
  Eigen::Matrix4d k;
  k << 12, 6 * l, -12, 6 * l,         //
      6 * l, 4 * l2, -6 * l, 2 * l2,  //
      -12, -6 * l, 12, -6 * l,        //
      6 * l, 2 * l2, -6 * l, 4 * l2;
  return k * (bending_stiffness / (l2 * l));
}

Eigen::Matrix4d GeometricStiffness(double axial_force, double length) {
  const double l = length, l2 = l * l;
  Eigen::Matrix4d k;
  k << 36, 3 * l, -36, 3 * l,      //
      3 * l, 4 * l2, -3 * l, -l2,  //
      -36, -3 * l, 36, -3 * l,     //
      3 * l, -l2, -3 * l, 4 * l2;
  return k * (axial_force / (30 * l));
}

Eigen::Matrix4d ConsistentMatrix(double per_length, double length) {
  const double l = length, l2 = l * l;
  Eigen::Matrix4d m;
  m << 156, 22 * l, 54, -13 * l,        //
      22 * l, 4 * l2, 13 * l, -3 * l2,  //
      54, 13 * l, 156, -22 * l,         //
      -13 * l, -3 * l2, -22 * l, 4 * l2;
  return m * (per_length * l / 420);
}

}  // namespace wt
