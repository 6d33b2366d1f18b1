/* ompl_grasp: the FCL geometry of a primitive shape (ShapeSpec, state_spaces/ShapeSpec.h). */
#ifndef OMPL_GRASP_VALIDITY_SHAPE_H
#define OMPL_GRASP_VALIDITY_SHAPE_H

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ompl_grasp/state_spaces/ShapeSpec.h"

namespace fcl
{
    template <typename S>
    class CollisionGeometry;
}

namespace ompl_grasp
{
    /** \brief FCL geometry for a shape, in the shape's frame S. The frustum is an fcl::Convex with
        \a frustumSegments side faces, a convex polyhedron the fcl::Convex of its hull. Throws ompl_grasp::Error for
        invalid specs. */
    std::shared_ptr<fcl::CollisionGeometry<double>> createCollisionGeometry(const ShapeSpec &shape,
                                                                             int frustumSegments = 32);

    struct TriangleMesh;
    /** \brief FCL convex geometry (fcl::Convex) of a closed convex triangle mesh (e.g. convexHullMesh()'s), in the
        mesh's frame. */
    std::shared_ptr<fcl::CollisionGeometry<double>> createConvexGeometry(const TriangleMesh &hull);
}  // namespace ompl_grasp

#endif
