/* ompl_grasp (private to CertifiedMotionValidator): what its two source files share. CertifiedMotionValidator.cpp
   builds the model (bodies, checked pairs) and holds the public entry points; CertifiedMotionBounds.cpp proves a
   segment free with the interval / clearance-bound machinery run() and bound() are made of. */
#ifndef OMPL_GRASP_VALIDITY_CERTIFIED_MOTION_INTERNAL_H
#define OMPL_GRASP_VALIDITY_CERTIFIED_MOTION_INTERNAL_H

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <fcl/narrowphase/distance.h>

#include "ompl_grasp/validity/CertifiedMotionValidator.h"

namespace ompl_grasp
{
    namespace detail
    {
        constexpr double kInf = std::numeric_limits<double>::infinity();
        /** Rounding allowance (m) subtracted from every clearance bound. */
        constexpr double kRound = 1e-9;

        /** Exact support function data of a primitive in its frame S (see ShapeType for the conventions). */
        struct Support
        {
            ShapeType type = ShapeType::Box;
            Eigen::Vector3d e = Eigen::Vector3d::Zero();  ///< box / ellipsoid half axes
            double r = 0.0;                                ///< radius (bottom radius of a frustum)
            double rTop = 0.0;                             ///< top radius of a truncated cone
            double hz = 0.0;                               ///< half height along z (half segment of a capsule)
            /** When set, the shape is this convex polytope (FCL's frustum), its vertices in S. */
            const std::vector<Eigen::Vector3d> *vertices = nullptr;
        };

        /** max over the shape of n.x, n in S. A frustum without its vertices is bounded by its circles (FCL's polygon
            lies inside). */
        inline double supportLocal(const Support &s, const Eigen::Vector3d &n)
        {
            if (s.vertices)
            {
                double best = -kInf;
                for (const Eigen::Vector3d &v : *s.vertices)
                    best = std::max(best, n.dot(v));
                return best;
            }
            switch (s.type)
            {
                case ShapeType::Box:
                    return std::abs(n.x()) * s.e.x() + std::abs(n.y()) * s.e.y() + std::abs(n.z()) * s.e.z();
                case ShapeType::Sphere:
                    return s.r * n.norm();
                case ShapeType::Cylinder:
                    return std::abs(n.z()) * s.hz + s.r * std::sqrt(n.x() * n.x() + n.y() * n.y());
                case ShapeType::Capsule:
                    return std::abs(n.z()) * s.hz + s.r * n.norm();
                case ShapeType::Cone:
                    return std::max(n.z() * s.hz, -n.z() * s.hz + s.r * std::sqrt(n.x() * n.x() + n.y() * n.y()));
                case ShapeType::TruncatedCone:
                {
                    const double rho = std::sqrt(n.x() * n.x() + n.y() * n.y());
                    return std::max(-n.z() * s.hz + s.r * rho, n.z() * s.hz + s.rTop * rho);
                }
                case ShapeType::Ellipsoid:
                    return n.cwiseProduct(s.e).norm();
                case ShapeType::ConvexPolyhedron:  // always given by its vertices
                    break;
            }
            return kInf;
        }

        /** Separating-plane lower bound (m) of the distance between A and B along the unit \a n (pointing from A
            toward B): min over B of n.b - max over A of n.a, minus the rounding allowance. Valid for every n. */
        inline double planeBound(const Support &a, const Eigen::Isometry3d &X_WA, const Support &b,
                                 const Eigen::Isometry3d &X_WB, const Eigen::Vector3d &n)
        {
            const double maxA = n.dot(X_WA.translation()) + supportLocal(a, X_WA.linear().transpose() * n);
            const double minB = n.dot(X_WB.translation()) - supportLocal(b, -(X_WB.linear().transpose() * n));
            return minB - maxA - kRound;
        }
    }  // namespace detail

    // ------------------------------------------------------------------------------------------------------------
    // The immutable model: bodies (robot geometries per hand set, the attached object) and checked pairs

    struct CertifiedMotionValidator::Model
    {
        struct Body
        {
            int link = -1;      ///< robot link the body belongs to (for reports)
            bool isHand = false;
            bool attached = false;
            int poseLink = -1;  ///< link whose world pose places the body
            Eigen::Isometry3d X_PB = Eigen::Isometry3d::Identity();  ///< body frame in poseLink's frame
            const fcl::CollisionGeometry<double> *geometry = nullptr;
            detail::Support support;
            double radius = 0.0;  ///< bounding radius about the body frame's origin (m)
            /** Movable joints (dof indices) that move the body, root first, and per joint the configuration-
                independent bound R (m) of the distance of the body's points from the joint's axis. */
            std::vector<int> dofs;
            std::vector<double> R;
        };
        struct Pair
        {
            int a = -1;           ///< body
            int b = -1;           ///< second body (self pair) or -1
            int object = -1;      ///< object geometry index (obstacle pair) or -1
            int first = 0;        ///< self pairs: the dofs from this position on are not shared by a and b
        };

        std::uint64_t generation = 0;
        bool movingHand = false;
        Eigen::VectorXd hand;     ///< the hand vector of the rigid hand (fixed model)
        std::vector<int> dofJoint;  ///< dof -> joint index (arm 0..armDof-1, then hand joints in hand-vector order)
        int armDof = kArmDof;       ///< the robot's arm joints: the hand's dofs start here
        std::vector<char> dofPrismatic;  ///< per dof: 1 for a prismatic joint (moves points by |dq|, no rotation)
        std::vector<Body> bodies;
        std::vector<Pair> pairs;
        std::vector<detail::Support> objectSupport;  ///< per object geometry of the scene
        /** Vertices of the polytope geometries (FCL's frustums) the supports point to: per object geometry, then the
            attached object (empty when not a polytope). */
        std::vector<std::vector<Eigen::Vector3d>> polytopes;
        std::vector<int> geometryBody;       ///< per robot geometry: its body with the main hand
        int stride = 1;  ///< max dofs per body + 1 (per-body suffix arrays)
        std::shared_ptr<const CertifiedMotionValidator::Attachment> attachment;  ///< keeps its geometries alive
    };

    // ------------------------------------------------------------------------------------------------------------
    // Per-thread scratch

    struct CertifiedMotionValidator::Workspace
    {
        struct Node
        {
            double t = 0.0;
            int refs = 0;
            ArmVector q = ArmVector::Zero();  ///< the node's arm configuration (rad)
            Eigen::VectorXd hand;             ///< and hand vector (moving-hand model only)
            std::vector<Eigen::Isometry3d> X;  ///< world pose of every body
            std::vector<double> sufA;          ///< per body (stride): suffix sums of w_j min(R_j, D_j)
            std::vector<char> aDone;           ///< per body: sufA and speed computed
            std::vector<double> speed;         ///< per body: largest speed of its points at the node (m per unit t)
            std::vector<Eigen::Vector3d> axisO, axisA;  ///< per dof: a point of the joint's axis and its direction (W)
            std::vector<double> lb;            ///< per pair: clearance lower bound (m)
            std::vector<double> dist;          ///< per pair: FCL's distance once queried (m)
            std::vector<unsigned char> level;  ///< per pair: the bound level reached (0 none, kSphereBound ...)
        };
        struct Interval
        {
            int a, b;          ///< nodes
            int begin, end;    ///< range of the pair stack
        };

        explicit Workspace(const RobotModel &model) : robot(model)
        {
            // FCL's own GJK: faster than libccd's here, and allocation-free (libccd's distance and collision
            // queries allocate their shape objects, its collision query and FCL's GJK collision query use EPA)
            q0.setConstant(std::numeric_limits<double>::quiet_NaN());
            q1 = q0;
            distanceRequest.enable_nearest_points = true;
            distanceRequest.gjk_solver_type = fcl::GST_INDEP;
        }

        RobotData robot;
        std::uint64_t generation = 0;
        const Model *model = nullptr;
        std::vector<Node> nodes;
        std::vector<int> freeNodes;
        std::vector<Interval> stack;
        std::vector<int> pairStack;
        std::vector<double> w;       ///< per dof: |dq| over the whole segment (rad)
        std::vector<double> dq;      ///< per dof: signed dq over the whole segment (rad)
        std::vector<double> segK;    ///< per body: bound of its points' acceleration (m per unit t^2)
        std::vector<double> segRc;   ///< per body (stride): suffix sums of w_j R_j
        std::vector<double> segB;    ///< per body (stride): suffix sums of w_j S_j
        std::vector<Eigen::Vector3d> dir;  ///< per pair: last FCL separating direction (world; self: in A's frame)
        std::vector<char> dirValid;
        /** Per pair: the configuration (arm, and hand for the moving-hand model: handDof values per pair) at
            which dir was computed, to judge whether it is still a good direction at another node. */
        std::vector<ArmVector, Eigen::aligned_allocator<ArmVector>> dirQ;
        std::vector<double> dirH;
        double length = 0.0;  ///< the current segment's length (rad)
        /** The previous segment's bounds at its end q1 (node arrays, swapped in and out), valid for this model. */
        std::vector<double> endLb, endDist;
        std::vector<unsigned char> endLevel;
        bool endValid = false;
        Eigen::VectorXd hand, hand0, hand1;
        ArmVector q0, q1, q;
        fcl::DistanceRequest<double> distanceRequest;
        fcl::DistanceResult<double> distanceResult;
        CertifyStats stats;

        void prepare(const Model &m)
        {
            if (generation == m.generation && model == &m)
                return;
            generation = m.generation;
            model = &m;
            const std::size_t nb = m.bodies.size(), np = m.pairs.size();
            for (Node &n : nodes)
                sizeNode(n);
            w.assign(m.dofJoint.size(), 0.0);
            dq.assign(m.dofJoint.size(), 0.0);
            segK.assign(nb, 0.0);
            segRc.assign(nb * m.stride, 0.0);
            segB.assign(nb * m.stride, 0.0);
            dir.assign(np, Eigen::Vector3d::Zero());
            dirValid.assign(np, 0);
            dirQ.assign(np, ArmVector::Zero());
            dirH.assign(np * m.hand.size(), 0.0);
            endLb.assign(np, 0.0);
            endDist.assign(np, 0.0);
            endLevel.assign(np, 0);
            endValid = false;
            hand.resize(static_cast<Eigen::Index>(m.hand.size()));
        }

        void sizeNode(Node &n) const
        {
            const std::size_t nb = model->bodies.size(), np = model->pairs.size();
            n.X.resize(nb);
            n.sufA.resize(nb * model->stride);
            n.aDone.resize(nb);
            n.speed.resize(nb);
            n.hand.resize(model->hand.size());
            n.axisO.resize(model->dofJoint.size());
            n.axisA.resize(model->dofJoint.size());
            n.lb.resize(np);
            n.dist.resize(np);
            n.level.resize(np);
        }

        int allocNode()
        {
            if (freeNodes.empty())
            {
                nodes.emplace_back();
                sizeNode(nodes.back());
                return static_cast<int>(nodes.size()) - 1;
            }
            const int i = freeNodes.back();
            freeNodes.pop_back();
            return i;
        }
        void release(int i)
        {
            if (--nodes[i].refs == 0)
                freeNodes.push_back(i);
        }
    };
}  // namespace ompl_grasp

#endif  // OMPL_GRASP_VALIDITY_CERTIFIED_MOTION_INTERNAL_H
