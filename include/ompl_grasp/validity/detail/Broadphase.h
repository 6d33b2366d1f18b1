/* ompl_grasp: cheap bounding-volume tests used before FCL narrow phase (internal). */
#ifndef OMPL_GRASP_VALIDITY_DETAIL_BROADPHASE_H
#define OMPL_GRASP_VALIDITY_DETAIL_BROADPHASE_H

#include <Eigen/Core>
#include <fcl/math/bv/AABB.h>

namespace ompl_grasp
{
    namespace detail
    {
        /** \brief True when the sphere (centre \a c, radius \a r, world frame) touches the world-aligned box. */
        inline bool sphereOverlapsBox(const Eigen::Vector3d &c, double r, const fcl::AABB<double> &box)
        {
            double d2 = 0.0;
            for (int i = 0; i < 3; ++i)
            {
                const double v = c[i] < box.min_[i] ? box.min_[i] - c[i] : (c[i] > box.max_[i] ? c[i] - box.max_[i] : 0.0);
                d2 += v * v;
            }
            return d2 <= r * r;
        }
    }  // namespace detail
}  // namespace ompl_grasp

#endif
