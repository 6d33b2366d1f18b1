#include "ompl_grasp/validity/CertifiedMotionValidator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include <fcl/geometry/shape/convex.h>
#include <fcl/narrowphase/distance.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/state_spaces/ArmStateSpace.h"
#include "ompl_grasp/validity/ArmValidityChecker.h"
#include "ompl_grasp/validity/detail/NearestPoints.h"

namespace ompl_grasp
{
    namespace
    {
        constexpr double kInf = std::numeric_limits<double>::infinity();
        /** Rounding allowance (m) subtracted from every clearance bound. */
        constexpr double kRound = 1e-9;
        /** Taken off FCL's distance to a mesh obstacle (m) before it serves as a lower bound: 50 x the GJK
            tolerance of a triangle-shape distance (DistanceRequest::distance_tolerance, 1e-6 m; tests/validity/
            test_mesh.cpp saw up to 3.3e-6 m between a mesh box and the primitive box at that tolerance). */
        constexpr double kMeshDistanceAllowance = 5e-5;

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

        Support makeSupport(const ShapeSpec &s)
        {
            Support out;
            out.type = s.type;
            const auto &d = s.dimensions;
            switch (s.type)
            {
                case ShapeType::Box:
                    out.e = Eigen::Vector3d(d[0], d[1], d[2]) / 2.0;
                    break;
                case ShapeType::Sphere:
                    out.r = d[0];
                    break;
                case ShapeType::Cylinder:
                case ShapeType::Cone:
                case ShapeType::Capsule:
                    out.hz = d[0] / 2.0;
                    out.r = d[1];
                    break;
                case ShapeType::Ellipsoid:
                    out.e = Eigen::Vector3d(d[0], d[1], d[2]);
                    break;
                case ShapeType::TruncatedCone:
                    out.hz = d[0] / 2.0;
                    out.r = d[1];
                    out.rTop = d[2];
                    break;
            }
            return out;
        }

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

        double secondsSince(std::chrono::steady_clock::time_point t0)
        {
            return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }

        enum Counter
        {
            kSegments,
            kCertified,
            kCollisions,
            kMargin,
            kMinStep,
            kInvalid,
            kStates,
            kCheap,
            kDistance,
            kContacts
        };
    }  // namespace

    double shapeSupport(const ShapeSpec &shape, const Eigen::Vector3d &n)
    {
        shape.validate("shapeSupport");
        return supportLocal(makeSupport(shape), n);
    }

    double separatingPlaneBound(const ShapeSpec &a, const Eigen::Isometry3d &X_WA, const ShapeSpec &b,
                                const Eigen::Isometry3d &X_WB, const Eigen::Vector3d &n)
    {
        a.validate("separatingPlaneBound: shape a");
        b.validate("separatingPlaneBound: shape b");
        return planeBound(makeSupport(a), X_WA, makeSupport(b), X_WB, n);
    }

    // ------------------------------------------------------------------------------------------------------------
    // Options, names, reports

    void CertifyOptions::validate() const
    {
        if (!std::isfinite(safetyMargin) || safetyMargin < 0.0)
            throwError("CertifyOptions::safetyMargin must be a finite value >= 0 (m), got ", safetyMargin);
        if (!std::isfinite(minStep) || !(minStep > 0.0))
            throwError("CertifyOptions::minStep must be a finite value > 0 (rad), got ", minStep);
        if (maxSplits < 1)
            throwError("CertifyOptions::maxSplits must be >= 1, got ", maxSplits);
    }

    const char *certifyStatusName(CertifyStatus status)
    {
        switch (status)
        {
            case CertifyStatus::Certified:
                return "certified";
            case CertifyStatus::Collision:
                return "collision";
            case CertifyStatus::MarginViolated:
                return "within the safety margin";
            case CertifyStatus::MinStepReached:
                return "not certified: min step reached";
            case CertifyStatus::InvalidState:
                return "invalid state";
        }
        return "unknown";
    }

    CertifyStats &CertifyStats::operator+=(const CertifyStats &o)
    {
        segments += o.segments;
        certified += o.certified;
        collisions += o.collisions;
        marginViolations += o.marginViolations;
        minStepReached += o.minStepReached;
        invalidStates += o.invalidStates;
        states += o.states;
        cheapBounds += o.cheapBounds;
        distanceQueries += o.distanceQueries;
        contacts += o.contacts;
        return *this;
    }

    std::string SegmentCertificate::describe(const CollisionScene &scene) const
    {
        std::ostringstream os;
        os << certifyStatusName(status);
        if (status == CertifyStatus::Certified || status == CertifyStatus::InvalidState)
            return os.str();
        const auto &links = scene.robot()->links();
        auto linkName = [&](int l) { return l >= 0 && l < static_cast<int>(links.size()) ? links[l].name : "?"; };
        if (linkA >= 0)
        {
            os << ": " << (attached ? "the object attached to link '" : "link '") << linkName(linkA) << "'";
            if (linkB >= 0)
                os << " with link '" << linkName(linkB) << "'";
            else if (object >= 0 && object < static_cast<int>(scene.objects().size()))
                os << " with object '" << scene.objects()[object].id << "'";
        }
        os << " at t = " << failureTime;
        return os.str();
    }

    std::string PathCertificate::describe(const CollisionScene &scene) const
    {
        std::ostringstream os;
        if (certified)
            os << "certified (" << stats.segments << " segments)";
        else
            os << "segment " << failedSegment << ": " << failure.describe(scene);
        return os.str();
    }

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
            Support support;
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
        std::vector<int> dofJoint;  ///< dof -> joint index (arm 0..6, then hand joints in hand-vector order)
        std::vector<Body> bodies;
        std::vector<Pair> pairs;
        std::vector<Support> objectSupport;  ///< per object geometry of the scene
        /** Vertices of the polytope geometries (FCL's frustums) the supports point to: per object geometry, then the
            attached object (empty when not a polytope). */
        std::vector<std::vector<Eigen::Vector3d>> polytopes;
        std::vector<int> geometryBody;       ///< per robot geometry: its body with the main hand
        int stride = 1;  ///< max dofs per body + 1 (per-body suffix arrays)
        std::shared_ptr<const CertifiedMotionValidator::Attachment> attachment;  ///< keeps its geometries alive
    };

    namespace
    {
        std::uint64_t nextGeneration()
        {
            static std::atomic<std::uint64_t> g{0};
            return ++g;
        }

        /** Fills body.dofs / body.R by walking from body.poseLink to the root: R for joint j is the length of the
            chain of fixed offsets from j's child frame down to the body frame plus the body's bounding radius (the
            joint's origin lies on its axis, so this bounds the distance from the axis for every joint value). */
        void chainBounds(const RobotModel &model, bool moving, const std::vector<int> &dofOfJoint,
                         CertifiedMotionValidator::Model::Body &body)
        {
            double acc = body.X_PB.translation().norm() + body.radius;
            body.dofs.clear();
            body.R.clear();
            for (int l = body.poseLink; model.links()[l].parentJoint >= 0;)
            {
                const RobotJoint &j = model.joints()[model.links()[l].parentJoint];
                const bool movable = moving ? j.type != JointType::Fixed : j.isArm;
                if (movable)
                {
                    body.dofs.push_back(dofOfJoint[model.links()[l].parentJoint]);
                    body.R.push_back(acc);
                }
                acc += j.X_PJ.translation().norm();
                l = j.parentLink;
            }
            std::reverse(body.dofs.begin(), body.dofs.end());
            std::reverse(body.R.begin(), body.R.end());
        }
    }  // namespace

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

    // ------------------------------------------------------------------------------------------------------------
    // Construction and setters

    CertifiedMotionValidator::CertifiedMotionValidator(const ompl::base::SpaceInformationPtr &si,
                                                       CollisionScenePtr scene, const Eigen::VectorXd &qHand,
                                                       const CertifyOptions &options)
      : ompl::base::MotionValidator(si), scene_(std::move(scene)), options_(options)
    {
        if (!scene_)
            throwError("CertifiedMotionValidator: null collision scene");
        if (si->getStateDimension() != static_cast<unsigned int>(kArmDof))
            throwError("CertifiedMotionValidator: the state space must have ", kArmDof, " dimensions (an ArmStateSpace), got ",
                       si->getStateDimension());
        options_.validate();
        for (auto &c : counters_)
            c.store(0);
        const CollisionScene *s = scene_.get();
        work_ = std::make_unique<detail::PerThread<Workspace>>([s] { return std::make_unique<Workspace>(*s->robot()); });
        workMoving_ =
            std::make_unique<detail::PerThread<Workspace>>([s] { return std::make_unique<Workspace>(*s->robot()); });
        setHandConfiguration(qHand.size() == 0 ? scene_->robot()->openHand() : qHand);
    }

    CertifiedMotionValidator::CertifiedMotionValidator(const ompl::base::SpaceInformationPtr &si,
                                                       const ArmValidityChecker &checker, const CertifyOptions &options)
      : CertifiedMotionValidator(si, checker.scene(), checker.handConfiguration(), options)
    {
        setHandVariants(checker.handVariants());
    }

    CertifiedMotionValidator::~CertifiedMotionValidator() = default;

    void CertifiedMotionValidator::setOptions(const CertifyOptions &options)
    {
        options.validate();
        options_ = options;
    }

    void CertifiedMotionValidator::setHandConfiguration(const Eigen::VectorXd &qHand)
    {
        if (qHand.size() != scene_->robot()->handDof())
            throwError("CertifiedMotionValidator::setHandConfiguration: expected ", scene_->robot()->handDof(),
                       " hand values, got ", qHand.size());
        if (!qHand.allFinite())
            throwError("CertifiedMotionValidator::setHandConfiguration: hand values must be finite");
        qHand_ = qHand;
        variants_.clear();
        rebuild();
    }

    void CertifiedMotionValidator::setHandVariants(const std::vector<Eigen::VectorXd> &variants)
    {
        for (std::size_t i = 0; i < variants.size(); ++i)
            if (variants[i].size() != scene_->robot()->handDof() || !variants[i].allFinite())
                throwError("CertifiedMotionValidator::setHandVariants: variant ", i, ": expected ",
                           scene_->robot()->handDof(), " finite hand values, got ", variants[i].size());
        variants_ = variants;
        rebuild();
    }

    /** What is attached: primitives fixed to one link and what they are checked against. */
    struct CertifiedMotionValidator::Attachment
    {
        struct Part
        {
            int link = -1;                                           ///< robot link it is fixed to
            ShapeSpec shape;
            Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();  ///< the part's frame in the link frame
            std::shared_ptr<fcl::CollisionGeometry<double>> geometry;
        };
        std::vector<Part> parts;
        int heldObject = -1;          ///< the held scene object (AttachedObject), -1 for an attached shape
        std::vector<char> skipObject; ///< per scene object: not checked against the parts (held object only)
        std::vector<char> mayTouch;   ///< per robot geometry: 1 = not checked (empty: no robot geometry checked)
    };

    void CertifiedMotionValidator::attachObject(const std::string &link, const ShapeSpec &shape,
                                                const Eigen::Isometry3d &X_LS)
    {
        const int l = scene_->robot()->requireLink(link);
        shape.validate("CertifiedMotionValidator::attachObject: shape");
        if (!X_LS.matrix().allFinite())
            throwError("CertifiedMotionValidator::attachObject: X_LS must be finite");
        // shapes add up; a held object (the other overload) is replaced
        auto a = attached_ && attached_->heldObject < 0 ? std::make_shared<Attachment>(*attached_)
                                                        : std::make_shared<Attachment>();
        a->parts.push_back({l, shape, X_LS, createCollisionGeometry(shape)});
        attached_ = a;
        rebuild();
    }

    void CertifiedMotionValidator::attachObject(const AttachedObject &held, bool checkSupports)
    {
        const auto &objs = scene_->objectGeometries();
        if (!held.valid() || held.object >= static_cast<int>(scene_->objects().size()) ||
            held.link >= static_cast<int>(scene_->robot()->links().size()))
            throwError("CertifiedMotionValidator::attachObject: invalid AttachedObject (object ", held.object,
                       ", link ", held.link, ")");
        if (held.geometries.size() != held.X_LS.size() || held.geometries.empty())
            throwError("CertifiedMotionValidator::attachObject: AttachedObject has ", held.geometries.size(),
                       " geometries and ", held.X_LS.size(), " poses");
        if (!held.mayTouch.empty() && held.mayTouch.size() != scene_->robotGeometries().size())
            throwError("CertifiedMotionValidator::attachObject: AttachedObject::mayTouch has ", held.mayTouch.size(),
                       " entries, expected ", scene_->robotGeometries().size());
        auto a = std::make_shared<Attachment>();
        a->heldObject = held.object;
        for (std::size_t k = 0; k < held.geometries.size(); ++k)
        {
            const int g = held.geometries[k];
            if (g < 0 || g >= static_cast<int>(objs.size()) || objs[g].object != held.object)
                throwError("CertifiedMotionValidator::attachObject: AttachedObject geometry ", g,
                           " is not a primitive of object ", held.object);
            a->parts.push_back({held.link, objs[g].shape, held.X_LS[k], objs[g].geometry});
        }
        a->skipObject.assign(scene_->objects().size(), 0);
        a->skipObject[held.object] = 1;
        if (!checkSupports)
            for (int o : held.supports)
                if (o >= 0 && o < static_cast<int>(a->skipObject.size()))
                    a->skipObject[o] = 1;
        a->mayTouch = held.mayTouch.empty() ? std::vector<char>(scene_->robotGeometries().size(), 0) : held.mayTouch;
        attached_ = a;
        rebuild();
    }

    void CertifiedMotionValidator::detachObject()
    {
        attached_.reset();
        rebuild();
    }

    bool CertifiedMotionValidator::hasAttachedObject() const
    {
        return static_cast<bool>(attached_);
    }

    void CertifiedMotionValidator::rebuild()
    {
        const RobotModel &model = *scene_->robot();
        const auto &geoms = scene_->robotGeometries();
        const auto &objs = scene_->objectGeometries();
        std::vector<int> dofOfJoint(model.joints().size(), -1);
        std::vector<int> dofJoint;
        for (int i = 0; i < kArmDof; ++i)
        {
            dofOfJoint[model.armJoints()[i]] = i;
            dofJoint.push_back(model.armJoints()[i]);
        }
        for (int k = 0; k < model.handDof(); ++k)
        {
            dofOfJoint[model.handJoints()[k]] = kArmDof + k;
            dofJoint.push_back(model.handJoints()[k]);
        }

        auto build = [&](bool moving) {
            auto m = std::make_shared<Model>();
            m->generation = nextGeneration();
            m->movingHand = moving;
            m->hand = qHand_;
            m->dofJoint = dofJoint;
            m->attachment = attached_;
            // Hand sets: the main hand, then (fixed model only) the variants.
            std::vector<const Eigen::VectorXd *> hands{&qHand_};
            if (!moving)
                for (const auto &v : variants_)
                    hands.push_back(&v);
            RobotData data(model);
            std::vector<std::vector<int>> bodyOf(hands.size(), std::vector<int>(geoms.size(), -1));
            for (std::size_t h = 0; h < hands.size(); ++h)
            {
                forwardKinematics(model, data, ArmVector::Zero(), *hands[h]);
                for (std::size_t g = 0; g < geoms.size(); ++g)
                {
                    const RobotGeometry &rg = geoms[g];
                    if (h > 0 && !rg.isHand)
                    {
                        bodyOf[h][g] = bodyOf[0][g];
                        continue;
                    }
                    Model::Body b;
                    b.link = rg.link;
                    b.isHand = rg.isHand;
                    b.geometry = rg.geometry.get();
                    b.support = makeSupport(rg.shape);
                    b.radius = rg.radius;
                    if (moving || !rg.isHand)
                    {
                        b.poseLink = rg.link;
                        b.X_PB = rg.X_LS;
                    }
                    else
                    {
                        b.poseLink = rg.anchorLink;
                        b.X_PB = data.X_WL[rg.anchorLink].inverse() * data.X_WL[rg.link] * rg.X_LS;
                    }
                    chainBounds(model, moving, dofOfJoint, b);
                    bodyOf[h][g] = static_cast<int>(m->bodies.size());
                    m->bodies.push_back(b);
                }
            }
            const std::size_t robotBodies = m->bodies.size();
            if (attached_)
            {
                forwardKinematics(model, data, ArmVector::Zero(), qHand_);
                for (const auto &part : attached_->parts)
                {
                    Model::Body b;
                    b.link = part.link;
                    b.attached = true;
                    b.geometry = part.geometry.get();
                    b.support = makeSupport(part.shape);
                    b.radius = boundingRadius(part.shape);
                    b.poseLink = part.link;
                    if (!moving)
                        while (model.links()[b.poseLink].isHand && model.links()[b.poseLink].parentJoint >= 0)
                            b.poseLink = model.joints()[model.links()[b.poseLink].parentJoint].parentLink;
                    b.X_PB = data.X_WL[b.poseLink].inverse() * data.X_WL[part.link] * part.X_LS;
                    chainBounds(model, moving, dofOfJoint, b);
                    m->bodies.push_back(b);
                }
            }
            // Obstacle pairs by the object modes (an attached shape is not a hand link); a held object is checked
            // against every other object, Ignored ones too, except the ones it skips (its supports on request).
            for (std::size_t bi = 0; bi < m->bodies.size(); ++bi)
                for (std::size_t o = 0; o < objs.size(); ++o)
                {
                    const ObjectMode mode = scene_->objectMode(objs[o].object);
                    if (m->bodies[bi].attached && attached_->heldObject >= 0)
                    {
                        if (attached_->skipObject[objs[o].object])
                            continue;
                    }
                    else if (mode == ObjectMode::Ignored || (mode == ObjectMode::HandAllowed && m->bodies[bi].isHand))
                        continue;
                    Model::Pair p;
                    p.a = static_cast<int>(bi);
                    p.object = static_cast<int>(o);
                    m->pairs.push_back(p);
                }
            // A held object against the robot geometries that may not touch it (with the main hand).
            auto selfPair = [&](int a, int b) {
                Model::Pair p;
                p.a = a;
                p.b = b;
                const auto &da = m->bodies[p.a].dofs, &db = m->bodies[p.b].dofs;
                while (p.first < static_cast<int>(std::min(da.size(), db.size())) && da[p.first] == db[p.first])
                    ++p.first;
                m->pairs.push_back(p);
            };
            if (attached_ && !attached_->mayTouch.empty())
                for (std::size_t bi = robotBodies; bi < m->bodies.size(); ++bi)
                    for (std::size_t g = 0; g < geoms.size(); ++g)
                        if (!attached_->mayTouch[g])
                            selfPair(static_cast<int>(bi), bodyOf[0][g]);
            // Self pairs: the filtered pairs with the main hand, and those with a hand member per variant.
            for (std::size_t h = 0; h < hands.size(); ++h)
                for (const auto &sp : scene_->selfPairs())
                {
                    if (h > 0 && !geoms[sp.first].isHand && !geoms[sp.second].isHand)
                        continue;
                    selfPair(bodyOf[h][sp.first], bodyOf[h][sp.second]);
                }
            // FCL's frustums are polytopes inscribed in the circles: their vertices give the exact support
            m->polytopes.resize(objs.size() + m->bodies.size() - robotBodies);
            auto vertices = [](const fcl::CollisionGeometry<double> *g, std::vector<Eigen::Vector3d> &out) {
                if (const auto *convex = dynamic_cast<const fcl::Convex<double> *>(g))
                    out.assign(convex->getVertices().begin(), convex->getVertices().end());
                return out.empty() ? nullptr : &out;
            };
            for (std::size_t o = 0; o < objs.size(); ++o)
            {
                m->objectSupport.push_back(makeSupport(objs[o].shape));
                m->objectSupport.back().vertices = vertices(objs[o].geometry.get(), m->polytopes[o]);
            }
            for (std::size_t bi = robotBodies; bi < m->bodies.size(); ++bi)
                m->bodies[bi].support.vertices =
                    vertices(m->bodies[bi].geometry, m->polytopes[objs.size() + bi - robotBodies]);
            m->geometryBody = bodyOf[0];
            for (const auto &b : m->bodies)
                m->stride = std::max(m->stride, static_cast<int>(b.dofs.size()) + 1);
            return std::shared_ptr<const Model>(m);
        };
        fixedModel_ = build(false);
        movingModel_ = build(true);
    }

    // ------------------------------------------------------------------------------------------------------------
    // Statistics

    CertifyStats CertifiedMotionValidator::stats() const
    {
        CertifyStats s;
        s.segments = counters_[kSegments].load();
        s.certified = counters_[kCertified].load();
        s.collisions = counters_[kCollisions].load();
        s.marginViolations = counters_[kMargin].load();
        s.minStepReached = counters_[kMinStep].load();
        s.invalidStates = counters_[kInvalid].load();
        s.states = counters_[kStates].load();
        s.cheapBounds = counters_[kCheap].load();
        s.distanceQueries = counters_[kDistance].load();
        s.contacts = counters_[kContacts].load();
        return s;
    }

    void CertifiedMotionValidator::resetStats()
    {
        for (auto &c : counters_)
            c.store(0);
    }

    void CertifiedMotionValidator::record(const SegmentCertificate &c) const
    {
        const CertifyStats &s = c.stats;
        const std::uint64_t v[kCounters] = {s.segments,       s.certified, s.collisions,  s.marginViolations,
                                            s.minStepReached, s.invalidStates, s.states,  s.cheapBounds,
                                            s.distanceQueries, s.contacts};
        for (int i = 0; i < kCounters; ++i)
            if (v[i])
                counters_[i].fetch_add(v[i], std::memory_order_relaxed);
    }

    // ------------------------------------------------------------------------------------------------------------
    // The proof

    namespace
    {
        using Model = CertifiedMotionValidator::Model;
        using Workspace = CertifiedMotionValidator::Workspace;
        using Node = Workspace::Node;

        /** Places every body at the node's configuration (arm ws.q, and ws.hand when the hand moves) and stores the
            axes of the joints that move on this segment. */
        void placeNode(const CollisionScene &scene, const Model &m, Workspace &ws, Node &n)
        {
            const RobotModel &model = *scene.robot();
            if (m.movingHand)
                forwardKinematics(model, ws.robot, ws.q, ws.hand);
            else
                armForwardKinematics(model, ws.robot, ws.q);
            for (std::size_t b = 0; b < m.bodies.size(); ++b)
                n.X[b] = ws.robot.X_WL[m.bodies[b].poseLink] * m.bodies[b].X_PB;
            for (std::size_t d = 0; d < m.dofJoint.size(); ++d)
                if (ws.w[d] > 0.0)
                {
                    const RobotJoint &j = model.joints()[m.dofJoint[d]];
                    const Eigen::Isometry3d &X = ws.robot.X_WL[j.childLink];
                    n.axisO[d] = X.translation();
                    n.axisA[d] = X.linear() * j.axis;
                }
            std::fill(n.aDone.begin(), n.aDone.end(), 0);
            std::fill(n.level.begin(), n.level.end(), 0);
            ++ws.stats.states;
        }

        /** The node's suffix sums of w_j min(R_j, D_j) for body \a bi, D_j = distance of the body's centre from
            joint j's axis plus its bounding radius (computed once per node and body). */
        inline const double *axisBounds(const Model &m, const Workspace &ws, Node &n, int bi)
        {
            double *suf = &n.sufA[bi * m.stride];
            if (n.aDone[bi])
                return suf;
            const Model::Body &b = m.bodies[bi];
            const int k = static_cast<int>(b.dofs.size());
            suf[k] = 0.0;
            const Eigen::Vector3d c = n.X[bi].translation();
            Eigen::Vector3d v = Eigen::Vector3d::Zero(), omega = Eigen::Vector3d::Zero();
            for (int i = k - 1; i >= 0; --i)
            {
                const int d = b.dofs[i];
                const double wj = ws.w[d];
                double term = 0.0;
                if (wj > 0.0)
                {
                    const Eigen::Vector3d lever = (c - n.axisO[d]).cross(n.axisA[d]);  // -(a x (c - o)), |.| = D
                    term = wj * std::min(b.R[i], lever.norm() + b.radius);
                    v -= ws.dq[d] * lever;
                    omega += ws.dq[d] * n.axisA[d];
                }
                suf[i] = suf[i + 1] + term;
            }
            // the centre's velocity plus the rotation about it, for every point within the bounding radius
            n.speed[bi] = v.norm() + omega.norm() * b.radius;
            n.aDone[bi] = 1;
            return suf;
        }

        /** Upper bounds of how far the points of pair p move relative to each other over [t, t + h] from node n
            (h in segment fractions, m): the smallest of M = Ac h (chain offsets), M = A h + B h^2 / 2 (distances
            from the joint axes) and M = V h + K h^2 / 2 (speed at the node, acceleration bound). */
        struct Motion
        {
            double Ac, A, B, V, K;

            double at(double h) const
            {
                return std::min(Ac * h, std::min(h * (A + 0.5 * B * h), h * (V + 0.5 * K * h)));
            }
            /** The largest h with M(h) <= c (c > 0): the largest of the three bounds' roots. */
            double reach(double c) const
            {
                const auto quadratic = [c](double lin, double quad) {
                    if (quad > 0.0)
                        return 2.0 * c / (lin + std::sqrt(lin * lin + 2.0 * quad * c));
                    return lin > 0.0 ? c / lin : kInf;
                };
                const double h1 = Ac > 0.0 ? c / Ac : kInf;
                return std::max(h1, std::max(quadratic(A, B), quadratic(V, K)));
            }
        };

        inline Motion motion(const Model &m, const Workspace &ws, Node &n, int p)
        {
            const Model::Pair &pr = m.pairs[p];
            const int s = m.stride;
            Motion mo;
            if (pr.b < 0)
            {
                mo.Ac = ws.segRc[pr.a * s];
                mo.B = ws.segB[pr.a * s];
                mo.A = axisBounds(m, ws, n, pr.a)[0];
                mo.V = n.speed[pr.a];
                mo.K = ws.segK[pr.a];
            }
            else
            {
                // only the joints the two links do not share move them apart (chain bounds); the speeds add
                mo.Ac = ws.segRc[pr.a * s + pr.first] + ws.segRc[pr.b * s + pr.first];
                mo.B = ws.segB[pr.a * s + pr.first] + ws.segB[pr.b * s + pr.first];
                mo.A = axisBounds(m, ws, n, pr.a)[pr.first] + axisBounds(m, ws, n, pr.b)[pr.first];
                mo.V = n.speed[pr.a] + n.speed[pr.b];
                mo.K = ws.segK[pr.a] + ws.segK[pr.b];
            }
            return mo;
        }

        /** Clearance left to pair p at node n (m): its lower bound minus the margin (kept from obstacles only). */
        inline double slack(const Model &m, const Node &n, int p, double margin)
        {
            return n.lb[p] - (m.pairs[p].b < 0 ? margin : 0.0);
        }

        /** Reach (segment fraction) from node n for pair p: the largest h whose motion bound stays below the
            clearance left (0 when none is left). */
        inline double reach(const Model &m, const Workspace &ws, Node &n, int p, double margin)
        {
            const double c = slack(m, n, p, margin);
            return c > 0.0 ? motion(m, ws, n, p).reach(c) : 0.0;
        }

        /** Whether pair p is proven apart on [t, t + h] from node n alone (no root needed). */
        inline bool coveredFrom(const Model &m, const Workspace &ws, Node &n, int p, double h, double margin)
        {
            const double c = slack(m, n, p, margin);
            return c > 0.0 && motion(m, ws, n, p).at(h) < c;
        }

        /** Clearance bound levels of a pair at a node, each tighter and dearer than the one before. */
        constexpr int kSphereBound = 1;  ///< bounding sphere against the object's box / the other sphere
        constexpr int kPlaneBound = 2;   ///< separating planes from the box's closest point and the last FCL result
        constexpr int kExactBound = 3;   ///< separating plane from FCL's nearest points (a distance query)

        enum class Event
        {
            None,
            Collision,
            Margin
        };

        /** Raises the pair's clearance lower bound at node n to at least \a level (kSphereBound, kPlaneBound,
            kExactBound). At kExactBound GJK's verdict "intersecting" is a collision, and a FCL distance below the
            margin (obstacle pairs) a margin violation. */
        Event ensureLevel(const CollisionScene &scene, const Model &m, Workspace &ws, Node &n, int p, int level,
                          double margin)
        {
            if (n.level[p] >= level)
                return Event::None;
            const Model::Pair &pr = m.pairs[p];
            const Model::Body &A = m.bodies[pr.a];
            const Eigen::Isometry3d &XA = n.X[pr.a];
            const Support *sb;
            const Eigen::Isometry3d *XB;
            const fcl::CollisionGeometry<double> *gb;
            const ObjectGeometry *og = nullptr;
            if (pr.b < 0)
            {
                og = &scene.objectGeometries()[pr.object];
                XB = &og->X_WS;
                gb = og->geometry.get();
                sb = nullptr;
            }
            else
            {
                XB = &n.X[pr.b];
                gb = m.bodies[pr.b].geometry;
                sb = &m.bodies[pr.b].support;
            }
            if (og)
                sb = &m.objectSupport[pr.object];
            const Eigen::Vector3d cA = XA.translation();
            if (n.level[p] < kSphereBound)
            {
                // bounding sphere of A against B's world box (obstacle) or bounding sphere (self pair)
                double lb;
                if (og)
                {
                    const Eigen::Vector3d out =
                        (og->aabb.min_ - cA).cwiseMax(cA - og->aabb.max_).cwiseMax(Eigen::Vector3d::Zero());
                    lb = out.norm() - A.radius - kRound;
                }
                else
                    lb = (XB->translation() - cA).norm() - A.radius - m.bodies[pr.b].radius - kRound;
                n.lb[p] = lb;
                n.level[p] = kSphereBound;
                if (level <= kSphereBound)
                    return Event::None;
            }
            if (n.level[p] < kPlaneBound)
            {
                double lb = n.lb[p];
                Eigen::Vector3d d;
                if (og)
                {
                    // toward the closest point of the object's oriented box to A's centre
                    const Eigen::Vector3d local = og->X_WS.linear().transpose() * (cA - og->X_WS.translation());
                    const Eigen::Vector3d diff = local - local.cwiseMax(-og->halfExtents).cwiseMin(og->halfExtents);
                    d = -(og->X_WS.linear() * diff);
                }
                else
                    d = XB->translation() - cA;
                const double dn = d.norm();
                if (dn > 1e-12)
                    lb = std::max(lb, planeBound(A.support, XA, *sb, *XB, d / dn));
                if (ws.dirValid[p])
                {
                    const Eigen::Vector3d nd = og ? ws.dir[p] : Eigen::Vector3d(XA.linear() * ws.dir[p]);
                    lb = std::max(lb, planeBound(A.support, XA, *sb, *XB, nd));
                }
                n.lb[p] = lb;
                n.level[p] = kPlaneBound;
                ++ws.stats.cheapBounds;
            }
            if (level >= kExactBound && n.level[p] < kExactBound)
            {
                ++ws.stats.distanceQueries;
                ws.distanceResult.clear();
                double d = kInf;
                try
                {
                    d = fcl::distance(A.geometry, XA, gb, *XB, ws.distanceRequest, ws.distanceResult);
                    // a mesh obstacle is not convex: its support here is its bounding box's, so no separating plane
                    // proves a link in a notch apart; FCL's distance to the triangles does, less its GJK tolerance
                    if (og && og->kind == ObjectGeometryKind::Mesh && d > kMeshDistanceAllowance &&
                        d - kMeshDistanceAllowance > n.lb[p])
                        n.lb[p] = d - kMeshDistanceAllowance;
                    Eigen::Vector3d pa, pb;
                    const bool points = detail::nearestPointsWorld(
                        ws.distanceResult, og && og->kind == ObjectGeometryKind::Mesh, XA, *XB, d, pa, pb);
                    const Eigen::Vector3d v = pb - pa;
                    const double vn = points ? v.norm() : 0.0;
                    if (d > 0.0 && vn > 1e-12 && std::isfinite(vn))
                    {
                        const Eigen::Vector3d nd = v / vn;
                        const double lb = planeBound(A.support, XA, *sb, *XB, nd);
                        if (lb > n.lb[p])
                            n.lb[p] = lb;
                        ws.dir[p] = og ? nd : Eigen::Vector3d(XA.linear().transpose() * nd);
                        ws.dirValid[p] = 1;
                        ws.dirQ[p] = n.q;
                        if (m.movingHand)
                            for (Eigen::Index k = 0; k < n.hand.size(); ++k)
                                ws.dirH[p * n.hand.size() + k] = n.hand[k];
                    }
                }
                catch (const std::exception &)
                {
                    d = kInf;  // no FCL answer: keep the closed-form bound
                }
                n.dist[p] = d;
                n.level[p] = kExactBound;
                // GJK reports intersecting shapes as distance -1 (no penetration depth is computed); a positive
                // separating-plane bound would prove them apart
                if (d <= 0.0 && n.lb[p] <= 0.0)
                {
                    ++ws.stats.contacts;
                    return Event::Collision;
                }
                if (margin > 0.0 && pr.b < 0 && d < margin)
                    return Event::Margin;
            }
            return Event::None;
        }
    }  // namespace

    namespace
    {
        /** Whether a distance query for pair p at node n is worth its cost on a piece of length len (see run()). */
        inline bool exactWorthIt(const Model &m, const Workspace &ws, const Node &n, int p, double len, double margin)
        {
            if (n.level[p] >= kExactBound)
                return false;
            if (n.lb[p] - (m.pairs[p].b < 0 ? margin : 0.0) <= 0.0)
                return true;
            if (!ws.dirValid[p])
                return true;
            // fresh: computed within two piece lengths of this node (rad), in this segment or another one
            double d2 = (n.q - ws.dirQ[p]).squaredNorm();
            if (m.movingHand)
                for (Eigen::Index k = 0; k < n.hand.size(); ++k)
                {
                    const double e = n.hand[k] - ws.dirH[p * n.hand.size() + k];
                    d2 += e * e;
                }
            const double near = 2.0 * len * ws.length;
            return d2 > near * near;
        }
    }  // namespace

    namespace
    {
        /** Sets the workspace up for the segment q0 -> q1 (hand0 -> hand1 when the hand moves): the joint rates and
            the per-body segment terms of the motion bounds. Returns the segment's length (rad). */
        double setupSegment(const Model &m, Workspace &ws, const ArmVector &q0, const ArmVector &q1,
                            const Eigen::VectorXd *hand0, const Eigen::VectorXd *hand1)
        {
            ws.q0 = q0;
            ws.q1 = q1;
            double len2 = (q1 - q0).squaredNorm();
            for (int i = 0; i < kArmDof; ++i)
            {
                ws.dq[i] = q1[i] - q0[i];
                ws.w[i] = std::abs(ws.dq[i]);
            }
            if (hand0)
            {
                ws.hand0 = *hand0;
                ws.hand1 = *hand1;
                for (Eigen::Index k = 0; k < hand0->size(); ++k)
                {
                    ws.dq[kArmDof + k] = (*hand1)[k] - (*hand0)[k];
                    ws.w[kArmDof + k] = std::abs(ws.dq[kArmDof + k]);
                }
                len2 += (*hand1 - *hand0).squaredNorm();
            }
            else
                for (std::size_t k = kArmDof; k < ws.w.size(); ++k)
                    ws.w[k] = ws.dq[k] = 0.0;
            ws.length = std::sqrt(len2);

            // per body: suffix sums of w_j R_j and of w_j S_j, S_j = sum_{k after j} R_k w_k
            for (std::size_t bi = 0; bi < m.bodies.size(); ++bi)
            {
                const Model::Body &b = m.bodies[bi];
                double *rc = &ws.segRc[bi * m.stride];
                double *sb = &ws.segB[bi * m.stride];
                const int k = static_cast<int>(b.dofs.size());
                rc[k] = sb[k] = 0.0;
                for (int i = k - 1; i >= 0; --i)
                {
                    const double wj = ws.w[b.dofs[i]];
                    rc[i] = rc[i + 1] + wj * b.R[i];
                    sb[i] = sb[i + 1] + wj * rc[i + 1];
                }
                // K = sum_j w_j (2 W_<j R_j + sum_{k >= j} w_k R_k), W_<j = sum of w over the joints before j
                double K = 0.0, before = 0.0;
                for (int i = 0; i < k; ++i)
                {
                    const double wj = ws.w[b.dofs[i]];
                    K += wj * (2.0 * before * b.R[i] + rc[i]);
                    before += wj;
                }
                ws.segK[bi] = K;
            }
            return ws.length;
        }

        /** A new node at t of the segment set up in ws (placed, bounds not computed yet); returns its index. */
        int addNode(const CollisionScene &scene, const Model &m, Workspace &ws, double t)
        {
            const int i = ws.allocNode();
            Node &n = ws.nodes[i];
            n.t = t;
            n.refs = 0;
            if (t <= 0.0)
                ws.q = ws.q0;
            else if (t >= 1.0)
                ws.q = ws.q1;
            else
                ws.q = ws.q0 + t * (ws.q1 - ws.q0);
            if (m.movingHand)
            {
                if (t >= 1.0)
                    ws.hand = ws.hand1;
                else
                    ws.hand = ws.hand0 + t * (ws.hand1 - ws.hand0);
                n.hand = ws.hand;
            }
            n.q = ws.q;
            placeNode(scene, m, ws, n);
            return i;
        }
    }  // namespace

    SegmentCertificate CertifiedMotionValidator::run(const ArmVector &q0, const ArmVector &q1,
                                                     const Eigen::VectorXd *hand0, const Eigen::VectorXd *hand1) const
    {
        SegmentCertificate out;
        out.stats.segments = 1;
        const RobotModel &robot = *scene_->robot();
        if (!robot.withinArmLimits(q0) || !robot.withinArmLimits(q1) ||
            (hand0 && (!hand0->allFinite() || !hand1->allFinite())))
        {
            out.status = CertifyStatus::InvalidState;
            out.lastValid = 0.0;
            out.failureTime = robot.withinArmLimits(q0) ? 1.0 : 0.0;
            out.stats.invalidStates = 1;
            return out;
        }
        const Model &m = hand0 ? *movingModel_ : *fixedModel_;
        Workspace &ws = (hand0 ? workMoving_ : work_)->local();  // each model keeps its caches
        ws.prepare(m);
        // the previous call of this model ended where this segment starts (a path's next segment, a trajectory's
        // next chord): its bounds there hold as they are
        const bool carryEnd = ws.endValid && q0 == ws.q1 && (!hand0 || *hand0 == ws.hand1);
        ws.stats = CertifyStats();
        const double length = setupSegment(m, ws, q0, q1, hand0, hand1);
        const double margin = options_.safetyMargin;
        const double minLen = length > 0.0 ? options_.minStep / length : kInf;  // min step in segment fraction

        auto makeNode = [&](double t) { return addNode(*scene_, m, ws, t); };

        ws.stack.clear();
        ws.freeNodes.clear();
        for (int i = 0; i < static_cast<int>(ws.nodes.size()); ++i)
            ws.freeNodes.push_back(i);
        const int n0 = makeNode(0.0);
        ws.nodes[n0].refs = 1;
        if (carryEnd)
        {
            // the previous segment ended here: its clearance bounds at that configuration hold as they are
            Node &n = ws.nodes[n0];
            std::swap(n.lb, ws.endLb);
            std::swap(n.dist, ws.endDist);
            std::swap(n.level, ws.endLevel);
        }
        const int n1 = makeNode(1.0);
        ws.nodes[n1].refs = 2;  // kept to the end: its bounds are handed to a segment that starts here
        const int np = static_cast<int>(m.pairs.size());
        ws.pairStack.resize(np);
        for (int p = 0; p < np; ++p)
            ws.pairStack[p] = p;
        ws.stack.push_back({n0, n1, 0, np});

        auto fail = [&](CertifyStatus status, double time, int p) {
            out.status = status;
            out.failureTime = time;
            if (p >= 0)
            {
                const Model::Pair &pr = m.pairs[p];
                out.linkA = m.bodies[pr.a].link;
                out.attached = m.bodies[pr.a].attached;
                if (pr.b >= 0)
                    out.linkB = m.bodies[pr.b].link;
                else
                    out.object = scene_->objectGeometries()[pr.object].object;
            }
        };
        auto eventStatus = [](Event e) {
            return e == Event::Collision ? CertifyStatus::Collision : CertifyStatus::MarginViolated;
        };

        // Depth first, left piece first: when a piece [a, b] fails, [0, a] is proven and every pair that is not
        // covered on [a, b] is free on [a, a + its reach from a].
        Workspace::Interval failed{-1, -1, 0, 0};
        std::size_t splits = 0;  // pieces split so far (options_.maxSplits bounds the work and the stack)
        while (!ws.stack.empty())
        {
            const Workspace::Interval iv = ws.stack.back();
            ws.stack.pop_back();
            Node &na = ws.nodes[iv.a];
            Node &nb = ws.nodes[iv.b];
            const double len = nb.t - na.t;
            ws.pairStack.resize(iv.end);
            const int ubegin = iv.end;
            double bestGap = -1.0, split = 0.5 * (na.t + nb.t);
            for (int k = iv.begin; k < iv.end; ++k)
            {
                const int p = ws.pairStack[k];
                // a zero-length piece (a zero-length segment) still needs its state proven free
                double ra = 0.0, rb = 0.0;
                bool covered = false;
                for (int level = kSphereBound; level <= kPlaneBound && !covered; ++level)
                {
                    ensureLevel(*scene_, m, ws, na, p, level, margin);
                    if (len > 0.0 && coveredFrom(m, ws, na, p, len, margin))
                    {
                        covered = true;  // from a alone: b's bound is not needed
                        break;
                    }
                    ensureLevel(*scene_, m, ws, nb, p, level, margin);
                    if (len > 0.0 && coveredFrom(m, ws, nb, p, len, margin))
                    {
                        covered = true;
                        break;
                    }
                    ra = reach(m, ws, na, p, margin);
                    rb = reach(m, ws, nb, p, margin);
                    covered = ra + rb >= len && (len > 0.0 || ra > 0.0);
                }
                if (covered)
                    continue;
                // A distance query at an end only when its plane bound may be far off: it proves nothing (a
                // possible contact) or its direction is not from a query of this segment near this piece (a
                // direction from a nearby query gives nearly the distance; the query would mostly be wasted).
                if (exactWorthIt(m, ws, na, p, len, margin))
                {
                    const Event ea = ensureLevel(*scene_, m, ws, na, p, kExactBound, margin);
                    if (ea != Event::None)
                    {
                        fail(eventStatus(ea), na.t, p);
                        break;
                    }
                    ra = reach(m, ws, na, p, margin);
                }
                if (exactWorthIt(m, ws, nb, p, len, margin))
                {
                    const Event eb = ensureLevel(*scene_, m, ws, nb, p, kExactBound, margin);
                    if (eb != Event::None)
                    {
                        fail(eventStatus(eb), nb.t, p);
                        break;
                    }
                    rb = reach(m, ws, nb, p, margin);
                }
                if (ra + rb >= len && (len > 0.0 || ra > 0.0))
                    continue;
                ws.pairStack.push_back(p);
                const double gap = len - ra - rb;
                if (gap > bestGap)
                {
                    bestGap = gap;
                    split = na.t + ra + 0.5 * gap;
                }
            }
            if (out.status == CertifyStatus::Certified && static_cast<int>(ws.pairStack.size()) > ubegin &&
                (len <= minLen || ++splits > options_.maxSplits))
                fail(CertifyStatus::MinStepReached, na.t, ws.pairStack[ubegin]);
            if (out.status != CertifyStatus::Certified)
            {
                failed = iv;
                break;
            }
            const int uend = static_cast<int>(ws.pairStack.size());
            if (uend > ubegin)
            {
                const int mid = makeNode(split);
                ws.nodes[mid].refs = 2;
                ws.nodes[iv.a].refs += 1;
                ws.nodes[iv.b].refs += 1;
                ws.stack.push_back({mid, iv.b, ubegin, uend});
                ws.stack.push_back({iv.a, mid, ubegin, uend});
            }
            ws.release(iv.a);
            ws.release(iv.b);
        }
        if (out.status != CertifyStatus::Certified)
        {
            // The proven prefix: a + the smallest reach from a of the pairs not covered on the failed piece (any
            // bound level is a valid bound; closed-form ones are computed for the pairs not looked at yet).
            Node &na = ws.nodes[failed.a];
            Node &nb = ws.nodes[failed.b];
            const double len = nb.t - na.t;
            double prefix = len;
            for (int k = failed.begin; k < failed.end; ++k)
            {
                const int p = ws.pairStack[k];
                ensureLevel(*scene_, m, ws, na, p, kPlaneBound, margin);
                ensureLevel(*scene_, m, ws, nb, p, kPlaneBound, margin);
                const double ra = reach(m, ws, na, p, margin), rb = reach(m, ws, nb, p, margin);
                if (ra + rb < len || len <= 0.0)
                    prefix = std::min(prefix, ra);
            }
            out.lastValid = std::max(0.0, std::min(na.t + prefix, out.failureTime));
            if (len <= 0.0)
                out.lastValid = 0.0;
        }

        {
            Node &n = ws.nodes[n1];
            std::swap(n.lb, ws.endLb);
            std::swap(n.dist, ws.endDist);
            std::swap(n.level, ws.endLevel);
            ws.endValid = true;
        }

        switch (out.status)
        {
            case CertifyStatus::Certified:
                out.stats.certified = 1;
                out.lastValid = 1.0;
                break;
            case CertifyStatus::Collision:
                out.stats.collisions = 1;
                break;
            case CertifyStatus::MarginViolated:
                out.stats.marginViolations = 1;
                break;
            case CertifyStatus::MinStepReached:
                out.stats.minStepReached = 1;
                break;
            case CertifyStatus::InvalidState:
                out.stats.invalidStates = 1;
                break;
        }
        const std::uint64_t seg = out.stats.segments;
        CertifyStats s = ws.stats;
        s.segments = seg;
        s.certified = out.stats.certified;
        s.collisions = out.stats.collisions;
        s.marginViolations = out.stats.marginViolations;
        s.minStepReached = out.stats.minStepReached;
        s.invalidStates = out.stats.invalidStates;
        out.stats = s;
        return out;
    }

    double CertifiedMotionValidator::motionBound(const ArmVector &q0, const ArmVector &q1, int geometry, double t,
                                                 double h) const
    {
        return bound(q0, q1, nullptr, nullptr, geometry, t, h);
    }

    double CertifiedMotionValidator::motionBoundMovingHand(const ArmVector &q0, const ArmVector &q1,
                                                           const Eigen::VectorXd &hand0, const Eigen::VectorXd &hand1,
                                                           int geometry, double t, double h) const
    {
        const int dof = scene_->robot()->handDof();
        if (hand0.size() != dof || hand1.size() != dof)
            throwError("CertifiedMotionValidator::motionBoundMovingHand: expected ", dof, " hand values, got ",
                       hand0.size(), " and ", hand1.size());
        return bound(q0, q1, &hand0, &hand1, geometry, t, h);
    }

    double CertifiedMotionValidator::bound(const ArmVector &q0, const ArmVector &q1, const Eigen::VectorXd *hand0,
                                           const Eigen::VectorXd *hand1, int geometry, double t, double h) const
    {
        if (geometry < 0 || geometry >= static_cast<int>(scene_->robotGeometries().size()))
            throwError("CertifiedMotionValidator::motionBound: geometry ", geometry, " is not in [0, ",
                       scene_->robotGeometries().size(), ")");
        if (!(t >= 0.0 && t <= 1.0) || !(h >= 0.0) || !std::isfinite(h))
            throwError("CertifiedMotionValidator::motionBound: t must be in [0, 1] and h >= 0, got t = ", t,
                       ", h = ", h);
        const Model &m = hand0 ? *movingModel_ : *fixedModel_;
        Workspace &ws = (hand0 ? workMoving_ : work_)->local();  // each model keeps its caches
        ws.prepare(m);
        ws.endValid = false;  // this call leaves no segment end to carry
        setupSegment(m, ws, q0, q1, hand0, hand1);
        ws.freeNodes.clear();
        for (int i = 0; i < static_cast<int>(ws.nodes.size()); ++i)
            ws.freeNodes.push_back(i);
        Node &n = ws.nodes[addNode(*scene_, m, ws, t)];
        const int b = m.geometryBody[geometry];
        axisBounds(m, ws, n, b);
        Motion mo;
        mo.Ac = ws.segRc[b * m.stride];
        mo.B = ws.segB[b * m.stride];
        mo.A = n.sufA[b * m.stride];
        mo.V = n.speed[b];
        mo.K = ws.segK[b];
        return mo.at(h);
    }

    SegmentCertificate CertifiedMotionValidator::certify(const ArmVector &q0, const ArmVector &q1) const
    {
        SegmentCertificate c = run(q0, q1, nullptr, nullptr);
        record(c);
        return c;
    }

    SegmentCertificate CertifiedMotionValidator::certifyMovingHand(const ArmVector &q0, const ArmVector &q1,
                                                                   const Eigen::VectorXd &hand0,
                                                                   const Eigen::VectorXd &hand1) const
    {
        const int dof = scene_->robot()->handDof();
        if (hand0.size() != dof || hand1.size() != dof)
            throwError("CertifiedMotionValidator::certifyMovingHand: expected ", dof, " hand values, got ", hand0.size(),
                       " and ", hand1.size());
        SegmentCertificate c = run(q0, q1, &hand0, &hand1);
        record(c);
        return c;
    }

    bool CertifiedMotionValidator::checkMotion(const ompl::base::State *s1, const ompl::base::State *s2) const
    {
        ArmVector a, b;
        ArmStateSpace::copyToArm(s1, a);
        ArmStateSpace::copyToArm(s2, b);
        const bool ok = certify(a, b).certified();
        if (ok)
            ++valid_;
        else
            ++invalid_;
        return ok;
    }

    bool CertifiedMotionValidator::checkMotion(const ompl::base::State *s1, const ompl::base::State *s2,
                                               std::pair<ompl::base::State *, double> &lastValid) const
    {
        ArmVector a, b;
        ArmStateSpace::copyToArm(s1, a);
        ArmStateSpace::copyToArm(s2, b);
        const SegmentCertificate c = certify(a, b);
        if (c.certified())
        {
            ++valid_;
            return true;
        }
        ++invalid_;
        lastValid.second = c.lastValid;
        if (lastValid.first)
            si_->getStateSpace()->interpolate(s1, s2, c.lastValid, lastValid.first);
        return false;
    }

    PathCertificate CertifiedMotionValidator::certifyPath(const ompl::geometric::PathGeometric &path) const
    {
        const auto t0 = std::chrono::steady_clock::now();
        PathCertificate out;
        out.certified = true;
        const std::size_t n = path.getStateCount();
        if (n == 0)
        {
            out.seconds = secondsSince(t0);
            return out;
        }
        ArmVector a = ArmStateSpace::toArm(path.getState(0)), b;
        const std::size_t segments = n == 1 ? 1 : n - 1;
        for (std::size_t i = 0; i < segments; ++i)
        {
            b = n == 1 ? a : ArmStateSpace::toArm(path.getState(i + 1));
            const SegmentCertificate c = certify(a, b);
            out.stats += c.stats;
            if (!c.certified())
            {
                out.certified = false;
                out.failedSegment = static_cast<int>(i);
                out.failure = c;
                break;
            }
            a = b;
        }
        out.seconds = secondsSince(t0);
        return out;
    }
}  // namespace ompl_grasp
