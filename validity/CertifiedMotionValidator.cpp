/* ompl_grasp: CertifiedMotionValidator's options and reports, construction, the model build and the public entry
   points. The proof itself (run(), the motion bounds) is in CertifiedMotionBounds.cpp; the shared structs are in
   CertifiedMotionInternal.h. */
#include "ompl_grasp/validity/CertifiedMotionValidator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <sstream>

#include <fcl/geometry/shape/convex.h>
#include <fcl/narrowphase/distance.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/state_spaces/ArmStateSpace.h"
#include "ompl_grasp/validity/ArmValidityChecker.h"
#include "CertifiedMotionInternal.h"

namespace ompl_grasp
{
    namespace
    {
        using detail::planeBound;
        using detail::Support;
        using detail::supportLocal;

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
                case ShapeType::ConvexPolyhedron:  // the vertices of its fcl::Convex, set by the caller
                    break;
            }
            return out;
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
    // Building the model (Model and Workspace are defined in CertifiedMotionInternal.h)

    namespace
    {
        std::uint64_t nextGeneration()
        {
            static std::atomic<std::uint64_t> g{0};
            return ++g;
        }

        /** Fills body.dofs / body.R by walking from body.poseLink to the root: R for revolute joint j is the length of
            the chain of fixed offsets (and prismatic travels) from j's child frame down to the body frame plus the
            body's bounding radius (the joint's origin lies on its axis, so this bounds the distance from the axis for
            every joint value); R = 1 for a prismatic joint. */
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
                const bool prismatic = j.type == JointType::Prismatic;
                if (movable)
                {
                    // a prismatic joint moves every point of the body by exactly |dq| (m per m)
                    body.dofs.push_back(dofOfJoint[model.links()[l].parentJoint]);
                    body.R.push_back(prismatic ? 1.0 : acc);
                }
                // a prismatic joint's travel lengthens the lever of the joints above it
                acc += j.X_PJ.translation().norm() + (prismatic ? std::max(std::abs(j.lower), std::abs(j.upper)) : 0.0);
                l = j.parentLink;
            }
            std::reverse(body.dofs.begin(), body.dofs.end());
            std::reverse(body.R.begin(), body.R.end());
        }
    }  // namespace

    // ------------------------------------------------------------------------------------------------------------
    // Construction and setters

    CertifiedMotionValidator::CertifiedMotionValidator(const ompl::base::SpaceInformationPtr &si,
                                                       CollisionScenePtr scene, const Eigen::VectorXd &qHand,
                                                       const CertifyOptions &options)
      : ompl::base::MotionValidator(si), scene_(std::move(scene)), options_(options)
    {
        if (!scene_)
            throwError("CertifiedMotionValidator: null collision scene");
        if (!scene_->robot() || si->getStateDimension() != static_cast<unsigned int>(scene_->robot()->armDof()) ||
            !std::dynamic_pointer_cast<ArmStateSpace>(si->getStateSpace()))
            throwError("CertifiedMotionValidator: the state space must be the robot's ArmStateSpace (",
                       scene_->robot() ? scene_->robot()->armDof() : 0, " dimensions), got ", si->getStateSpace()->getName(),
                       " with ", si->getStateDimension());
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
        // the models are built on first use (model()): a validator made for one kind of call (a trajectory's
        // moving-hand chords, a planner's fixed-hand checks) builds only the model it needs
        fixedModel_.reset();
        movingModel_.reset();
        fixedReady_.store(nullptr, std::memory_order_release);
        movingReady_.store(nullptr, std::memory_order_release);
    }

    const CertifiedMotionValidator::Model &CertifiedMotionValidator::model(bool movingHand) const
    {
        std::atomic<const Model *> &ready = movingHand ? movingReady_ : fixedReady_;
        if (const Model *m = ready.load(std::memory_order_acquire))
            return *m;
        std::lock_guard<std::mutex> lock(modelMutex_);
        if (const Model *m = ready.load(std::memory_order_acquire))
            return *m;
        std::shared_ptr<const Model> &slot = movingHand ? movingModel_ : fixedModel_;
        slot = buildModel(movingHand);
        ready.store(slot.get(), std::memory_order_release);
        return *slot;
    }

    std::shared_ptr<const CertifiedMotionValidator::Model> CertifiedMotionValidator::buildModel(bool movingHand) const
    {
        const RobotModel &model = *scene_->robot();
        const auto &geoms = scene_->robotGeometries();
        const auto &objs = scene_->objectGeometries();
        std::vector<int> dofOfJoint(model.joints().size(), -1);
        std::vector<int> dofJoint;
        for (int i = 0; i < model.armDof(); ++i)
        {
            dofOfJoint[model.armJoints()[i]] = i;
            dofJoint.push_back(model.armJoints()[i]);
        }
        for (int k = 0; k < model.handDof(); ++k)
        {
            dofOfJoint[model.handJoints()[k]] = model.armDof() + k;
            dofJoint.push_back(model.handJoints()[k]);
        }

        auto build = [&](bool moving) {
            auto m = std::make_shared<Model>();
            m->generation = nextGeneration();
            m->movingHand = moving;
            m->hand = qHand_;
            m->dofJoint = dofJoint;
            m->armDof = model.armDof();
            m->dofPrismatic.clear();
            for (int j : dofJoint)
                m->dofPrismatic.push_back(model.joints()[j].type == JointType::Prismatic ? 1 : 0);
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
        return build(movingHand);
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
