/* ompl_grasp: the grasped object as the goal region sees it: approach parts and bounds of its real surface. */
#ifndef OMPL_GRASP_GOALS_GRASP_TARGET_H
#define OMPL_GRASP_GOALS_GRASP_TARGET_H

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ompl_grasp/goals/ObjectAbstraction.h"
#include "ompl_grasp/goals/Primitive.h"
#include "ompl_grasp/validity/Scene.h"

namespace ompl_grasp
{
    /** \brief One part of a target the approach rules are sampled on: a primitive at a world pose. */
    struct ApproachPart
    {
        PrimitivePtr primitive;                                   ///< in its frame P
        Eigen::Isometry3d X_WP{Eigen::Isometry3d::Identity()};    ///< world pose of P
        double weight{1.0};                                       ///< sampling weight (> 0)
        std::string source;  ///< "primitive", "abstraction part 0", "abstraction part 1 (convex polyhedron)"
    };

    class GraspTarget;
    /** \brief Shared pointer to an immutable target. */
    using GraspTargetPtr = std::shared_ptr<const GraspTarget>;

    /** \brief What the goal region needs of the object to grasp (an exact primitive or a triangle mesh).

        The approach rules come from approachParts(): the primitive itself, or for a mesh the parts of its
        abstraction (ObjectAbstractor; a part that fits no primitive approached as its convex hull). Everything
        about contact is computed on the real geometry: the hand closes against the scene's collision geometry of the
        object (the mesh's BVH), contacts and normals are FCL's nearest points on it, and the bounds below are
        conservative for it. Immutable: share between threads. Frames: world W. Units: m. */
    class GraspTarget
    {
    public:
        /** \brief The target for scene object \a object: one primitive, or one mesh (no primitives, no planes).
            \a abstraction configures the abstraction of a mesh. Throws ompl_grasp::Error naming the object (and
            \a who) for planes, several primitives or meshes, a mix of both, or a mesh the abstraction refuses. */
        static GraspTargetPtr create(const SceneObject &object, const AbstractionOptions &abstraction,
                                     const std::string &who);

        /** \brief Whether the target is a mesh (else an exact primitive). */
        bool isMesh() const
        {
            return mesh_ != nullptr;
        }

        /** \brief The parts approach candidates are sampled on (at least one; for a primitive, itself). */
        const std::vector<ApproachPart> &approachParts() const
        {
            return parts_;
        }

        /** \brief The abstraction of a mesh target (empty for a primitive). */
        const std::optional<Abstraction> &abstraction() const
        {
            return abstraction_;
        }

        /** \brief A lower bound on the distance (m) from \a p_W to the object: <= the true distance outside, <= 0
            inside. Primitive: Primitive::distanceLowerBound. Mesh: the distance to a 26-plane bounding polytope
            (k-DOP) of its vertices, a convex superset. Allocation-free. */
        double distanceLowerBound(const Eigen::Vector3d &p_W) const;

        /** \brief Whether inwardNormal() is exact (primitives); for a mesh the hand takes the normal from FCL's
            nearest points on the triangles. */
        bool hasExactNormals() const
        {
            return !isMesh();
        }

        /** \brief Inward unit normal at the surface point nearest to \a p_W (primitives only: the analytic one). */
        Eigen::Vector3d inwardNormal(const Eigen::Vector3d &p_W) const;

        /** \brief Centre of mass (world, uniform density): the primitive's, or the mesh's volume centroid (the
            centroid of its surface when it is open or has no volume). */
        const Eigen::Vector3d &centerOfMass() const
        {
            return com_W_;
        }

        /** \brief Largest distance (m) of the surface from centerOfMass(): the torque scale of grasp wrenches. */
        double characteristicLength() const
        {
            return characteristicLength_;
        }

        /** \brief Radius (m) of a sphere about centerOfMass() containing the object. */
        double boundingRadius() const
        {
            return characteristicLength_;
        }

        /** \brief E.g. "cylinder h=0.12 r=0.03" or "mesh of 2400 triangles (abstraction: cylinder h=... r=...)". */
        const std::string &describe() const
        {
            return description_;
        }

    private:
        GraspTarget() = default;

        PrimitivePtr primitive_;                  ///< the exact primitive (primitive targets)
        Eigen::Isometry3d X_OW_{Eigen::Isometry3d::Identity()};
        std::shared_ptr<const TriangleMesh> mesh_;  ///< the mesh (mesh targets), frame M
        std::vector<Eigen::Vector4d> dop_;        ///< mesh: bounding planes n . x + d <= 0 (world, unit n)
        std::vector<ApproachPart> parts_;
        std::optional<Abstraction> abstraction_;
        Eigen::Vector3d com_W_{Eigen::Vector3d::Zero()};
        double characteristicLength_{0.0};
        std::string description_;
    };
}  // namespace ompl_grasp

#endif
