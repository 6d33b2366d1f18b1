/* ompl_grasp: the nearest points of an FCL distance query, in the world frame and argument order (internal). */
#ifndef OMPL_GRASP_VALIDITY_DETAIL_NEAREST_POINTS_H
#define OMPL_GRASP_VALIDITY_DETAIL_NEAREST_POINTS_H

#include <cmath>

#include <Eigen/Geometry>
#include <fcl/narrowphase/distance_result.h>

namespace ompl_grasp
{
    namespace detail
    {
        /** \brief The nearest points (on A, on B; world frame) of fcl::distance(A, X_A, B, X_B) = \a d. For primitive
            pairs they are FCL's in order. When B is a mesh (BVH), FCL 0.7 returns (mesh point, shape point) whatever
            the argument order, in the world frame, or for a sphere in the two objects' local frames: both readings
            are tried and the one whose points are \a d apart is taken. False when neither is (no trusted points). */
        inline bool nearestPointsWorld(const fcl::DistanceResult<double> &r, bool bIsMesh, const Eigen::Isometry3d &X_A,
                                       const Eigen::Isometry3d &X_B, double d, Eigen::Vector3d &pA, Eigen::Vector3d &pB)
        {
            const double tol = 1e-6 + 1e-4 * std::abs(d);
            auto fits = [&](const Eigen::Vector3d &a, const Eigen::Vector3d &b) {
                return a.allFinite() && b.allFinite() && std::abs((a - b).norm() - d) <= tol;
            };
            if (!bIsMesh)
            {
                pA = r.nearest_points[0];
                pB = r.nearest_points[1];
                return pA.allFinite() && pB.allFinite();
            }
            if (fits(r.nearest_points[1], r.nearest_points[0]))
            {
                pA = r.nearest_points[1];
                pB = r.nearest_points[0];
                return true;
            }
            const Eigen::Vector3d a = X_A * r.nearest_points[1], b = X_B * r.nearest_points[0];
            if (fits(a, b))
            {
                pA = a;
                pB = b;
                return true;
            }
            return false;
        }
    }  // namespace detail
}  // namespace ompl_grasp

#endif
