/* ompl_grasp: CertifiedMotionValidator (issue 18): segments are accepted only when proven free; the proof never
   accepts what a dense check at 1e-5 rad finds colliding, and it rejects what discrete checking at today's
   resolution misses. */
#include <cmath>
#include <iostream>
#include <memory>
#include <thread>
#include <vector>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/ompl_plugins/BiGraspRRT.h"
#include "ompl_grasp/ompl_plugins/GraspProblem.h"
#include "ompl_grasp/state_spaces/ArmStateSpace.h"
#include "ompl_grasp/validity/ArmValidityChecker.h"
#include "ompl_grasp/validity/AttachedObject.h"
#include "ompl_grasp/validity/CertifiedMotionValidator.h"
#include "ompl_grasp/validity/CollisionScene.h"
#include "ompl_grasp/validity/Scene.h"
#include "../test_common.h"

using namespace ompl_grasp;

namespace
{
    /** Robot, collision scene, space information (today's resolution 0.001) and the discrete checker. */
    struct World
    {
        RobotModelPtr model;
        CollisionScenePtr scene;
        std::shared_ptr<ArmStateSpace> space;
        ompl::base::SpaceInformationPtr si;
        ArmValidityCheckerPtr checker;

        World(const std::vector<SceneObject> &objects, const Eigen::Isometry3d &X_WB = Eigen::Isometry3d::Identity())
        {
            RobotModelOptions opt;
            opt.X_WB = X_WB;
            model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf(), opt);
            scene = std::make_shared<CollisionScene>(model, objects);
            finish();
        }
        World(RobotModelPtr m, CollisionScenePtr s) : model(std::move(m)), scene(std::move(s))
        {
            finish();
        }
        static World bundled(const std::string &name)
        {
            const Scene sc = loadScene(ompl_grasp_test::sourcePath("scenes/" + name + ".yaml"));
            return World(sc.objects, sc.basePose->toIsometry());
        }
        void finish()
        {
            space = std::make_shared<ArmStateSpace>(model);
            si = std::make_shared<ompl::base::SpaceInformation>(space);
            checker = std::make_shared<ArmValidityChecker>(si, scene);
            si->setStateValidityChecker(checker);
            si->setStateValidityCheckingResolution(0.001);
            si->setup();
        }
        /** OMPL's DiscreteMotionValidator at today's resolution. */
        bool discreteAccepts(const ArmVector &a, const ArmVector &b) const
        {
            ompl::base::ScopedState<> s1(space), s2(space);
            ArmStateSpace::copyFromArm(a, s1.get());
            ArmStateSpace::copyFromArm(b, s2.get());
            return si->checkMotion(s1.get(), s2.get());
        }
        ArmVector randomState(ompl::RNG &rng) const
        {
            ArmVector q;
            for (int i = 0; i < kArmDof; ++i)
                q[i] = rng.uniformReal(model->armLower()[i], model->armUpper()[i]);
            return q;
        }
    };

    /** First t in [0, 1] at which \a checker rejects the arm state, checked at most \a step rad apart (-1: none). */
    double denseFirstHit(const ArmValidityChecker &checker, const ArmVector &q0, const ArmVector &q1, double step)
    {
        const int n = std::max(1, static_cast<int>(std::ceil((q1 - q0).norm() / step)));
        for (int k = 0; k <= n; ++k)
        {
            const double t = static_cast<double>(k) / n;
            if (!checker.isValid(ArmVector(q0 + t * (q1 - q0))))
                return t;
        }
        return -1.0;
    }

    /** A short segment starting near the collision boundary: from a random valid state, march along a random
        direction until the first collision, back off, and turn the direction randomly (toward and away from what
        was hit). False when the march found nothing or the ends left the limits. */
    bool nearBoundarySegment(const World &w, ompl::RNG &rng, double minLen, double maxLen, ArmVector &q0, ArmVector &q1)
    {
        const ArmVector q = w.randomState(rng);
        if (!w.checker->isValid(q))
            return false;
        ArmVector d;
        for (int i = 0; i < kArmDof; ++i)
            d[i] = rng.gaussian01();
        d.normalize();
        ArmVector prev = q;
        for (int k = 1; k <= 60; ++k)
        {
            const ArmVector next = q + (0.03 * k) * d;
            if (!w.model->withinArmLimits(next))
                return false;
            if (!w.checker->isValid(next))
            {
                ArmVector lo = prev, hi = next;  // lo valid, hi colliding
                for (int b = 0; b < 12; ++b)
                {
                    const ArmVector mid = 0.5 * (lo + hi);
                    (w.checker->isValid(mid) ? lo : hi) = mid;
                }
                q0 = lo - rng.uniformReal(0.0, 0.01) * d;
                ArmVector e;
                for (int i = 0; i < kArmDof; ++i)
                    e[i] = d[i] + 0.7 * rng.gaussian01();
                q1 = q0 + rng.uniformReal(minLen, maxLen) * e.normalized();
                return w.model->withinArmLimits(q0) && w.model->withinArmLimits(q1) && w.checker->isValid(q0);
            }
            prev = next;
        }
        return false;
    }

    /** Points of a robot link primitive in its frame: a box's corners, points spread over a sphere, a cylinder's
        rims (the URDF primitives). */
    std::vector<Eigen::Vector3d> surfacePoints(const ShapeSpec &shape)
    {
        std::vector<Eigen::Vector3d> out;
        const auto &d = shape.dimensions;
        if (shape.type == ShapeType::Box)
            for (int c = 0; c < 8; ++c)
                out.emplace_back((c & 1) ? d[0] / 2 : -d[0] / 2, (c & 2) ? d[1] / 2 : -d[1] / 2,
                                 (c & 4) ? d[2] / 2 : -d[2] / 2);
        else if (shape.type == ShapeType::Sphere)
        {
            for (int x = -1; x <= 1; ++x)
                for (int y = -1; y <= 1; ++y)
                    for (int z = -1; z <= 1; ++z)
                        if (x || y || z)
                            out.push_back(d[0] * Eigen::Vector3d(x, y, z).normalized());
        }
        else if (shape.type == ShapeType::Cylinder)
            for (int k = 0; k < 16; ++k)
            {
                const double a = M_PI * k / 8.0;
                out.emplace_back(d[1] * std::cos(a), d[1] * std::sin(a), k % 2 ? d[0] / 2 : -d[0] / 2);
            }
        return out;
    }

    SceneObject singlePrimitive(const std::string &id, const ShapeSpec &shape, const Eigen::Isometry3d &X_WS)
    {
        SceneObject o;
        o.id = id;
        ScenePrimitive p;
        p.shape = shape;
        p.X_WS = X_WS;
        o.primitives.push_back(p);
        return o;
    }

    /** A segment of the stretched arm swinging about the base with the hand rolled, and a small obstacle \a shape
        (oriented along X_SR relative to the motion frame) that touches a finger-box corner half way between two
        of the discrete validator's samples but no robot geometry at any sample: found by trying every corner of
        every box geometry. Returns false if none fits. */
    bool cornerPocketObstacle(const ShapeSpec &shape, ArmVector &q0, ArmVector &q1, Eigen::Isometry3d &X_WS)
    {
        auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf());
        CollisionScene empty(model, {});
        auto spacePtr = std::make_shared<ArmStateSpace>(model);
        ArmStateSpace &space = *spacePtr;
        space.setLongestValidSegmentFraction(0.001);
        space.setup();
        q0 << 0.0, 1.2, 0.0, 1.2, 0.0, 0.4, 0.785;
        q1 = q0;
        q1[0] += 0.2;  // the base joint: the fingers travel ~11 mm between samples, diagonally to their faces
        ompl::base::ScopedState<> s1(spacePtr), s2(spacePtr);
        ArmStateSpace::copyFromArm(q0, s1.get());
        ArmStateSpace::copyFromArm(q1, s2.get());
        const unsigned n = space.validSegmentCount(s1.get(), s2.get());
        auto obstacle = createCollisionGeometry(shape);
        CollisionData cd(empty);
        const auto &geoms = empty.robotGeometries();
        auto placed = [&](double t) {
            updateRobotGeometry(empty, cd, ArmVector(q0 + t * (q1 - q0)), model->openHand());
            return cd.X_WG;
        };
        fcl::CollisionRequest<double> rq;
        for (unsigned k = n / 2; k + 1 < n; ++k)
        {
            const double tk = static_cast<double>(k) / n, tk1 = static_cast<double>(k + 1) / n;
            const auto Xm = placed(0.5 * (tk + tk1)), Xa = placed(tk), Xb = placed(tk1);
            const auto samples = {&Xa, &Xb};
            for (std::size_t g = 0; g < geoms.size(); ++g)
            {
                if (geoms[g].shape.type != ShapeType::Box)
                    continue;
                const Eigen::Vector3d e = geoms[g].halfExtents;
                const Eigen::Vector3d v = (Xb[g].translation() - Xa[g].translation()).normalized();
                for (int c = 0; c < 8; ++c)
                {
                    const Eigen::Vector3d local((c & 1) ? e.x() : -e.x(), (c & 2) ? e.y() : -e.y(),
                                                (c & 4) ? e.z() : -e.z());
                    const Eigen::Vector3d corner = Xm[g] * local;
                    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
                    // 0.7 mm inside the corner, the obstacle's x axis along the geometry's motion
                    X.translation() = corner + (Xm[g].translation() - corner).normalized() * 7e-4;
                    X.linear().col(0) = v;
                    X.linear().col(1) = v.unitOrthogonal();
                    X.linear().col(2) = v.cross(X.linear().col(1));
                    bool hit = false;
                    for (const auto *Xs : samples)
                        for (std::size_t h = 0; h < geoms.size() && !hit; ++h)
                        {
                            fcl::CollisionResult<double> rs;
                            fcl::collide(geoms[h].geometry.get(), (*Xs)[h], obstacle.get(), X, rq, rs);
                            hit = rs.isCollision();
                        }
                    if (!hit)
                    {
                        X_WS = X;
                        return true;
                    }
                }
            }
        }
        return false;
    }

    /** Checks a constructed miss: discrete checking accepts the segment, a dense check collides, the certified
        validator rejects it with a collision (or, never accepting, as not certified). */
    void expectMissedByDiscreteButRejected(const ShapeSpec &shape)
    {
        ArmVector q0, q1;
        Eigen::Isometry3d X_WS;
        ASSERT_TRUE(cornerPocketObstacle(shape, q0, q1, X_WS));
        World w({singlePrimitive("Obstacle", shape, X_WS)});
        ASSERT_TRUE(w.checker->isValid(q0));
        ASSERT_TRUE(w.checker->isValid(q1));
        EXPECT_TRUE(w.discreteAccepts(q0, q1)) << "the discrete validator at resolution 0.001 should miss it";
        const double hit = denseFirstHit(*w.checker, q0, q1, 1e-5);
        EXPECT_GE(hit, 0.0) << "the dense check should find the contact";
        CertifiedMotionValidator cmv(w.si, *w.checker);
        const SegmentCertificate c = cmv.certify(q0, q1);
        EXPECT_FALSE(c.certified());
        EXPECT_EQ(c.status, CertifyStatus::Collision) << c.describe(*w.scene);
        EXPECT_EQ(c.object, 0);
        EXPECT_LE(c.lastValid, hit + 1e-9);
        // through OMPL
        w.si->setMotionValidator(std::make_shared<CertifiedMotionValidator>(w.si, *w.checker));
        w.si->setup();
        EXPECT_FALSE(w.discreteAccepts(q0, q1));
    }
}  // namespace

TEST(CertifyOptions, RejectsBadValuesNamingTheField)
{
    CertifyOptions o;
    EXPECT_NO_THROW(o.validate());
    o.safetyMargin = -0.01;
    EXPECT_ERROR_MATCHES(o.validate(), "safetyMargin");
    o.safetyMargin = std::nan("");
    EXPECT_ERROR_MATCHES(o.validate(), "safetyMargin");
    o.safetyMargin = 0.01;
    o.minStep = 0.0;
    EXPECT_ERROR_MATCHES(o.validate(), "minStep");
    o.minStep = -1e-3;
    EXPECT_ERROR_MATCHES(o.validate(), "minStep");
    o.minStep = std::numeric_limits<double>::infinity();
    EXPECT_ERROR_MATCHES(o.validate(), "minStep");
    o.minStep = 1e-6;
    o.maxSplits = 0;
    EXPECT_ERROR_MATCHES(o.validate(), "maxSplits");

    World w({});
    CertifyOptions bad;
    bad.minStep = 0.0;
    EXPECT_ERROR_MATCHES(CertifiedMotionValidator(w.si, *w.checker, bad), "minStep");
    CertifiedMotionValidator cmv(w.si, *w.checker);
    bad = CertifyOptions();
    bad.safetyMargin = -1.0;
    EXPECT_ERROR_MATCHES(cmv.setOptions(bad), "safetyMargin");
    EXPECT_EQ(cmv.options().safetyMargin, 0.0);
}

TEST(CertifiedMotionValidator, RejectsBadConstruction)
{
    World w({});
    EXPECT_ERROR_MATCHES(CertifiedMotionValidator(w.si, CollisionScenePtr()), "null collision scene");
    EXPECT_ERROR_MATCHES(CertifiedMotionValidator(w.si, w.scene, Eigen::VectorXd::Zero(3)), "expected 8 hand values, got 3");
    CertifiedMotionValidator cmv(w.si, w.scene);
    EXPECT_ERROR_MATCHES(cmv.setHandVariants({Eigen::VectorXd::Zero(2)}), "variant 0: expected 8");
    Eigen::VectorXd nanHand = w.model->openHand();
    nanHand[0] = std::nan("");
    EXPECT_ERROR_MATCHES(cmv.setHandConfiguration(nanHand), "finite");
    EXPECT_ERROR_MATCHES(cmv.attachObject("no_such_link", ShapeSpec{ShapeType::Sphere, {0.02}}, Eigen::Isometry3d::Identity()),
                         "no_such_link");
    EXPECT_ERROR_MATCHES(cmv.attachObject("bh_palm", ShapeSpec{ShapeType::Sphere, {-1.0}}, Eigen::Isometry3d::Identity()),
                         "attachObject");
    EXPECT_ERROR_MATCHES(cmv.certifyMovingHand(ArmVector::Zero(), ArmVector::Zero(), Eigen::VectorXd::Zero(8),
                                               Eigen::VectorXd::Zero(7)),
                         "expected 8 hand values");
}

TEST(CertifiedMotionValidator, SeparatingPlaneBoundsAreLowerBoundsAndTightAlongTheClosestPoints)
{
    // Random poses of every shape pair: any direction gives a bound below FCL's distance (which GJK approaches
    // from above); the direction between FCL's nearest points gives (nearly) the distance itself.
    const std::vector<ShapeSpec> shapes = {
        {ShapeType::Box, {0.1, 0.05, 0.2}},      {ShapeType::Sphere, {0.04}},
        {ShapeType::Cylinder, {0.2, 0.05}},      {ShapeType::Cone, {0.15, 0.06}},
        {ShapeType::Ellipsoid, {0.05, 0.08, 0.03}}, {ShapeType::Capsule, {0.1, 0.03}},
        {ShapeType::TruncatedCone, {0.12, 0.06, 0.03}}};
    ompl::RNG rng(11);
    fcl::DistanceRequest<double> req;
    req.enable_nearest_points = true;
    req.gjk_solver_type = fcl::GST_INDEP;
    int separated = 0, tight = 0;
    for (int trial = 0; trial < 1500; ++trial)
    {
        const ShapeSpec &a = shapes[trial % shapes.size()];
        const ShapeSpec &b = shapes[(trial / shapes.size()) % shapes.size()];
        auto random = [&](double spread) {
            Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
            double qv[4];
            rng.quaternion(qv);
            X.linear() = Eigen::Quaterniond(qv[3], qv[0], qv[1], qv[2]).toRotationMatrix();
            X.translation() = Eigen::Vector3d(rng.uniformReal(-spread, spread), rng.uniformReal(-spread, spread),
                                              rng.uniformReal(-spread, spread));
            return X;
        };
        const Eigen::Isometry3d XA = random(0.0), XB = random(0.3);
        auto ga = createCollisionGeometry(a), gb = createCollisionGeometry(b);
        fcl::DistanceResult<double> res;
        const double d = fcl::distance(ga.get(), XA, gb.get(), XB, req, res);
        fcl::CollisionRequest<double> creq;
        fcl::CollisionResult<double> cres;
        fcl::collide(ga.get(), XA, gb.get(), XB, creq, cres);
        Eigen::Vector3d n(rng.gaussian01(), rng.gaussian01(), rng.gaussian01());
        n.normalize();
        const double anyBound = separatingPlaneBound(a, XA, b, XB, n);
        if (cres.isCollision())
        {
            EXPECT_LE(anyBound, 1e-9) << "a separating plane through colliding shapes";
            continue;
        }
        ++separated;
        EXPECT_LE(anyBound, d + 1e-6);
        const Eigen::Vector3d v = res.nearest_points[1] - res.nearest_points[0];
        if (v.norm() < 1e-9)
            continue;
        const double best = separatingPlaneBound(a, XA, b, XB, v.normalized());
        EXPECT_LE(best, d + 1e-6);
        // FCL's frustum is a 32-gon inscribed in the circles the bound uses: up to r (1 - cos(pi / 32)) looser
        const auto slack = [](const ShapeSpec &x) {
            return x.type == ShapeType::TruncatedCone ? x.dimensions[1] * (1.0 - std::cos(M_PI / 32.0)) : 0.0;
        };
        if (best >= d - 1e-4 - slack(a) - slack(b))
            ++tight;
    }
    EXPECT_GT(separated, 500);
    EXPECT_GE(tight, 0.99 * separated) << tight << " of " << separated;
    // exact for two spheres along their centres
    const ShapeSpec s{ShapeType::Sphere, {0.1}};
    Eigen::Isometry3d XB = Eigen::Isometry3d::Identity();
    XB.translation() = Eigen::Vector3d(0.5, 0.0, 0.0);
    EXPECT_NEAR(separatingPlaneBound(s, Eigen::Isometry3d::Identity(), s, XB, Eigen::Vector3d::UnitX()), 0.3, 1e-8);
    EXPECT_NEAR(shapeSupport(ShapeSpec{ShapeType::Box, {0.2, 0.4, 0.6}}, Eigen::Vector3d(1, -1, 1)), 0.6, 1e-12);
}

TEST(CertifiedMotionValidator, MotionBoundsContainTheTrueMotion)
{
    // Over random pieces of random segments, no point of any robot geometry (box corners, points on spheres and on
    // cylinder rims, the centre) moves farther than the proof's bound, with the hand fixed and with the hand moving.
    World w({});
    CertifiedMotionValidator cmv(w.si, *w.checker);
    const RobotModel &model = *w.model;
    const auto &geoms = w.scene->robotGeometries();
    RobotData rd(model);
    ompl::RNG rng(21);
    double worst = 0.0;
    for (int trial = 0; trial < 400; ++trial)
    {
        const ArmVector q0 = w.randomState(rng);
        ArmVector q1;
        for (int i = 0; i < kArmDof; ++i)
            q1[i] = q0[i] + rng.uniformReal(-1.0, 1.0);
        const bool moving = trial % 2 == 1;
        Eigen::VectorXd h0 = w.checker->handConfiguration(), h1 = h0;
        if (moving)
            for (Eigen::Index k = 0; k < h0.size(); ++k)
            {
                h0[k] = rng.uniformReal(0.0, 1.5);
                h1[k] = rng.uniformReal(0.0, 1.5);
            }
        const double t = rng.uniformReal(0.0, 1.0);
        const double h = (1.0 - t) * rng.uniformReal(0.0, 1.0) * (trial % 3 == 0 ? 0.02 : 1.0);
        auto placed = [&](double s) {
            forwardKinematics(model, rd, ArmVector(q0 + s * (q1 - q0)), Eigen::VectorXd(h0 + s * (h1 - h0)));
            std::vector<Eigen::Isometry3d> X;
            for (const auto &g : geoms)
                X.push_back(rd.X_WL[g.link] * g.X_LS);
            return X;
        };
        const auto X0 = placed(t);
        for (int k = 1; k <= 4; ++k)
        {
            const double dh = h * k / 4.0;
            const auto X1 = placed(t + dh);
            for (std::size_t g = 0; g < geoms.size(); ++g)
            {
                const double bound = moving ? cmv.motionBoundMovingHand(q0, q1, h0, h1, static_cast<int>(g), t, dh)
                                            : cmv.motionBound(q0, q1, static_cast<int>(g), t, dh);
                double disp = (X1[g].translation() - X0[g].translation()).norm();
                for (const Eigen::Vector3d &p : surfacePoints(geoms[g].shape))
                    disp = std::max(disp, (X1[g] * p - X0[g] * p).norm());
                EXPECT_LE(disp, bound + 1e-12) << geoms[g].link << " t " << t << " h " << dh;
                if (bound > 1e-9)
                    worst = std::max(worst, disp / bound);
            }
        }
    }
    EXPECT_GT(worst, 0.3) << "the bound should not be hopelessly loose";
    EXPECT_ERROR_MATCHES(cmv.motionBound(ArmVector::Zero(), ArmVector::Zero(), 999, 0.0, 0.1), "geometry 999");
    EXPECT_ERROR_MATCHES(cmv.motionBound(ArmVector::Zero(), ArmVector::Zero(), 0, 1.5, 0.1), "t must be in");
}

TEST(CertifiedMotionValidator, GrazeMissedByDiscreteCheckingIsRejected)
{
    // a 0.5 mm ball clipped by a finger corner between two samples 13 mm apart
    expectMissedByDiscreteButRejected(ShapeSpec{ShapeType::Sphere, {5e-4}});
}

TEST(CertifiedMotionValidator, ThinPlateBetweenSamplesIsRejected)
{
    // a 1 mm plate across the motion of a finger corner between two samples
    expectMissedByDiscreteButRejected(ShapeSpec{ShapeType::Box, {1e-3, 4e-3, 4e-3}});
}

TEST(CertifiedMotionValidator, FreeSpaceSegmentsAreCertified)
{
    World w({});
    CertifiedMotionValidator cmv(w.si, *w.checker);
    ompl::RNG rng(3);
    int tried = 0, certified = 0;
    while (tried < 60)
    {
        const ArmVector q0 = w.randomState(rng);
        ArmVector d;
        for (int i = 0; i < kArmDof; ++i)
            d[i] = rng.gaussian01();
        const ArmVector q1 = q0 + rng.uniformReal(0.1, 1.5) * d.normalized();
        if (!w.model->withinArmLimits(q1) || denseFirstHit(*w.checker, q0, q1, 2e-3) >= 0.0)
            continue;
        ++tried;
        const SegmentCertificate c = cmv.certify(q0, q1);
        certified += c.certified();
        EXPECT_TRUE(c.certified()) << c.describe(*w.scene);
    }
    EXPECT_EQ(certified, tried);
    // the folded-away posture to a stretched one, and a pure base rotation
    ArmVector a = ArmVector::Zero(), b;
    b << 1.0, 1.0, 0.0, 1.0, 0.0, 0.5, 0.0;
    EXPECT_TRUE(cmv.certify(a, b).certified());
    ArmVector c = b;
    c[0] = -1.0;
    EXPECT_TRUE(cmv.certify(b, c).certified());
}

namespace
{
    /** \a count short segments starting near the obstacles of a bundled scene (and the robot itself): the certified
        ones are brute-force checked every 1e-5 rad and must be free; a reported collision must be one. */
    void expectAgreementWithDenseCheck(const std::string &sceneName, int count, unsigned seed,
                                       const std::vector<SceneObject> &extra = {})
    {
        Scene sc = loadScene(ompl_grasp_test::sourcePath("scenes/" + sceneName + ".yaml"));
        sc.objects.insert(sc.objects.end(), extra.begin(), extra.end());
        World w(sc.objects, sc.basePose->toIsometry());
        CertifiedMotionValidator cmv(w.si, *w.checker);
        ompl::RNG rng(seed);
        int segments = 0, certified = 0, denseHits = 0, rejectedFree = 0;
        while (segments < count)
        {
            ArmVector q0, q1;
            if (!nearBoundarySegment(w, rng, 0.002, 0.01, q0, q1))
                continue;
            ++segments;
            const SegmentCertificate c = cmv.certify(q0, q1);
            if (!c.certified())
            {
                EXPECT_NE(c.status, CertifyStatus::InvalidState);
                if (c.status == CertifyStatus::Collision)
                {
                    EXPECT_FALSE(w.checker->isValid(ArmVector(q0 + c.failureTime * (q1 - q0))));
                }
                else
                    ++rejectedFree;
                continue;
            }
            ++certified;
            const double hit = denseFirstHit(*w.checker, q0, q1, 1e-5);
            if (hit >= 0.0)
                ++denseHits;
            EXPECT_LT(hit, 0.0) << sceneName << ": certified segment collides at t = " << hit;
        }
        EXPECT_EQ(denseHits, 0);
        EXPECT_GT(certified, segments / 4) << "the proof should cover most free segments";
        EXPECT_LT(rejectedFree, segments / 50 + 1) << "rejections without a found collision";
        std::cout << sceneName << ": " << segments << " segments, " << certified << " certified, " << rejectedFree
                  << " rejected without a collision\n";
    }
}  // namespace

TEST(CertifiedMotionValidator, NeverCertifiesWhatTheDenseCheckHits)
{
    // 2000 segments of 0.002 - 0.01 rad near the table scene's obstacles
    expectAgreementWithDenseCheck("motion_bench_maker/table", 2000, 2024);
}

TEST(CertifiedMotionValidator, NeverCertifiesWhatTheDenseCheckHitsNearPrimitives)
{
    // the cone, the truncated cone (FCL's polytope) and the ellipsoid targets
    for (const char *scene : {"shape_cone", "shape_truncated_cone", "shape_ellipsoid"})
        expectAgreementWithDenseCheck(scene, 250, 7);
}

TEST(CertifiedMotionValidator, NeverCertifiesWhatTheDenseCheckHitsNearMeshesAndPlanes)
{
    // the non-convex L-bracket mesh of mesh_obstacle_table (its notch: only FCL's distance to the triangles proves a
    // link there apart), and the table with a tilted wall (a plane: solid beyond x ~ 1.05)
    SceneObject wall;
    wall.id = "Wall";
    ScenePlane plane;
    plane.coef = Eigen::Vector4d(-1, 0.1, 0.05, 1.05);
    wall.planes.push_back(plane);
    expectAgreementWithDenseCheck("mesh_obstacle_table", 600, 11);
    expectAgreementWithDenseCheck("motion_bench_maker/table", 600, 11, {wall});
}

TEST(CertifiedMotionValidator, SelfCollisionIsCovered)
{
    // Empty scene: only the filtered self pairs can stop a segment.
    World w({});
    CertifiedMotionValidator cmv(w.si, *w.checker);
    ompl::RNG rng(77);
    int segments = 0, selfHits = 0;
    while (segments < 200)
    {
        ArmVector q0, q1;
        if (!nearBoundarySegment(w, rng, 0.003, 0.015, q0, q1))
            continue;
        ++segments;
        const SegmentCertificate c = cmv.certify(q0, q1);
        if (c.status == CertifyStatus::Collision)
        {
            ++selfHits;
            EXPECT_GE(c.linkB, 0) << "an empty scene only has self-collisions: " << c.describe(*w.scene);
        }
        if (c.certified())
        {
            EXPECT_LT(denseFirstHit(*w.checker, q0, q1, 1e-5), 0.0);
        }
    }
    EXPECT_GT(selfHits, 10);
}

TEST(CertifiedMotionValidator, LastValidIsAProvenPrefix)
{
    World w = World::bundled("motion_bench_maker/table");
    auto cmv = std::make_shared<CertifiedMotionValidator>(w.si, *w.checker);
    ompl::RNG rng(5);
    int checked = 0;
    ompl::base::ScopedState<> s1(w.space), s2(w.space), last(w.space);
    while (checked < 40)
    {
        ArmVector q0, q1;
        if (!nearBoundarySegment(w, rng, 0.05, 0.2, q0, q1))
            continue;
        const double hit = denseFirstHit(*w.checker, q0, q1, 1e-4);
        if (hit < 0.0)
            continue;
        ++checked;
        ArmStateSpace::copyFromArm(q0, s1.get());
        ArmStateSpace::copyFromArm(q1, s2.get());
        std::pair<ompl::base::State *, double> lastValid(last.get(), -1.0);
        ASSERT_FALSE(cmv->checkMotion(s1.get(), s2.get(), lastValid));
        EXPECT_GE(lastValid.second, 0.0);
        EXPECT_LE(lastValid.second, hit + 1e-9);
        const ArmVector ql = ArmStateSpace::toArm(last.get());
        EXPECT_LT((ql - (q0 + lastValid.second * (q1 - q0))).norm(), 1e-9);
        EXPECT_TRUE(w.checker->isValid(ql));
        EXPECT_LT(denseFirstHit(*w.checker, q0, ql, 1e-4), 0.0);
        if (lastValid.second > 0.0)
        {
            EXPECT_TRUE(cmv->certify(q0, ql).certified());
        }
    }
    EXPECT_EQ(cmv->getInvalidMotionCount(), 40u);
}

TEST(CertifiedMotionValidator, ZeroLengthSegmentsCheckTheirState)
{
    World w = World::bundled("motion_bench_maker/table");
    CertifiedMotionValidator cmv(w.si, *w.checker);
    ompl::RNG rng(8);
    int valid = 0, invalid = 0;
    while (valid < 20 || invalid < 20)
    {
        const ArmVector q = w.randomState(rng);
        const bool ok = w.checker->isValid(q);
        if ((ok && valid >= 20) || (!ok && invalid >= 20))
            continue;
        (ok ? valid : invalid) += 1;
        const SegmentCertificate c = cmv.certify(q, q);
        EXPECT_EQ(c.certified(), ok) << c.describe(*w.scene);
        if (!ok)
        {
            EXPECT_EQ(c.status, CertifyStatus::Collision);
        }
    }
    ArmVector out = ArmVector::Zero();
    out[0] = 10.0;
    const SegmentCertificate c = cmv.certify(ArmVector::Zero(), out);
    EXPECT_EQ(c.status, CertifyStatus::InvalidState);
    EXPECT_STREQ(certifyStatusName(c.status), "invalid state");
}

TEST(CertifiedMotionValidator, CertifyPathReportsTheFailingSegment)
{
    World w = World::bundled("motion_bench_maker/table");
    CertifiedMotionValidator cmv(w.si, *w.checker);
    ompl::RNG rng(9);
    // a short detour of certified segments from a state near an obstacle and back, then into the obstacle
    ArmVector hitA, hitB;
    while (!nearBoundarySegment(w, rng, 0.1, 0.2, hitA, hitB) || denseFirstHit(*w.checker, hitA, hitB, 1e-3) < 0.0)
    {
    }
    std::vector<ArmVector> states{hitA};
    while (states.size() < 4)
    {
        ArmVector d;
        for (int i = 0; i < kArmDof; ++i)
            d[i] = rng.gaussian01();
        const ArmVector next = states.back() + 0.05 * d.normalized();
        if (w.model->withinArmLimits(next) && cmv.certify(states.back(), next).certified() &&
            cmv.certify(next, hitA).certified())
            states.push_back(next);
    }
    states.push_back(hitA);
    auto makePath = [&](bool intoObstacle) {
        ompl::geometric::PathGeometric path(w.si);
        ompl::base::ScopedState<> s(w.space);
        for (const auto &x : states)
        {
            ArmStateSpace::copyFromArm(x, s.get());
            path.append(s.get());
        }
        if (intoObstacle)
        {
            ArmStateSpace::copyFromArm(hitB, s.get());
            path.append(s.get());
        }
        return path;
    };
    const int last = static_cast<int>(states.size()) - 1;  // index of the segment into the obstacle
    const PathCertificate pc = cmv.certifyPath(makePath(true));
    EXPECT_FALSE(pc.certified);
    EXPECT_EQ(pc.failedSegment, last);
    EXPECT_EQ(pc.failure.status, CertifyStatus::Collision);
    EXPECT_EQ(pc.stats.segments, static_cast<std::uint64_t>(last + 1));
    EXPECT_EQ(pc.stats.certified, static_cast<std::uint64_t>(last));
    EXPECT_NE(pc.describe(*w.scene).find("segment " + std::to_string(last) + ": collision: link '"), std::string::npos)
        << pc.describe(*w.scene);
    EXPECT_GE(pc.seconds, 0.0);

    const PathCertificate ok = cmv.certifyPath(makePath(false));
    EXPECT_TRUE(ok.certified) << ok.describe(*w.scene);
    EXPECT_EQ(ok.failedSegment, -1);
    EXPECT_EQ(ok.stats.segments, static_cast<std::uint64_t>(last));
    EXPECT_NE(ok.describe(*w.scene).find("certified"), std::string::npos);

    // a minimum step longer than every segment: the first segment that needs a split ends "not certified"
    CertifyOptions coarse;
    coarse.minStep = 10.0;
    CertifiedMotionValidator strict(w.si, *w.checker, coarse);
    const PathCertificate ns = strict.certifyPath(makePath(false));
    ASSERT_FALSE(ns.certified) << "segments near an obstacle need splitting";
    EXPECT_EQ(ns.failure.status, CertifyStatus::MinStepReached);
    EXPECT_NE(ns.describe(*w.scene).find("not certified: min step reached"), std::string::npos) << ns.describe(*w.scene);

    ompl::geometric::PathGeometric empty(w.si);
    EXPECT_TRUE(cmv.certifyPath(empty).certified);
}

TEST(CertifiedMotionValidator, MinStepEndsTheProofAsNotCertified)
{
    // A hand swinging 0.1 mm above a box: its proof needs pieces far shorter than 0.01 rad.
    auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf());
    ArmVector q0, q1;
    q0 << -0.1, 1.3, 0.0, 1.3, 0.0, 0.4, 0.0;
    q1 = q0;
    q1[0] = 0.1;
    RobotData rd(*model);
    forwardKinematics(*model, rd, ArmVector(0.5 * (q0 + q1)), model->openHand());
    const Eigen::Vector3d below = rd.X_WL[model->graspFrame()].translation();
    // the box far below first: the smallest distance of the robot to it along the segment (dense, FCL GJK)
    const ShapeSpec boxShape{ShapeType::Box, {0.5, 0.5, 0.1}};
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(below.x(), below.y(), -5.0);
    CollisionScene probe(model, {});
    CollisionData cd(probe);
    auto box = createCollisionGeometry(boxShape);
    fcl::DistanceRequest<double> req;
    req.gjk_solver_type = fcl::GST_INDEP;
    double dmin = 1e9;
    for (int k = 0; k <= 2000; ++k)
    {
        updateRobotGeometry(probe, cd, ArmVector(q0 + (k / 2000.0) * (q1 - q0)), model->openHand());
        for (std::size_t g = 0; g < cd.X_WG.size(); ++g)
        {
            fcl::DistanceResult<double> res;
            dmin = std::min(dmin, fcl::distance(probe.robotGeometries()[g].geometry.get(), cd.X_WG[g], box.get(), X, req, res));
        }
    }
    X.translation().z() += dmin - 1e-4;
    World w(model, std::make_shared<CollisionScene>(model, std::vector<SceneObject>{singlePrimitive("Box", boxShape, X)}));
    ASSERT_LT(denseFirstHit(*w.checker, q0, q1, 1e-4), 0.0);
    CertifiedMotionValidator fine(w.si, *w.checker);
    const SegmentCertificate ok = fine.certify(q0, q1);
    EXPECT_TRUE(ok.certified()) << ok.describe(*w.scene);
    CertifyOptions coarse;
    coarse.minStep = 0.01;
    CertifiedMotionValidator cmv(w.si, *w.checker, coarse);
    const SegmentCertificate c = cmv.certify(q0, q1);
    EXPECT_EQ(c.status, CertifyStatus::MinStepReached) << c.describe(*w.scene);
    EXPECT_EQ(cmv.stats().minStepReached, 1u);
    EXPECT_GE(c.failureTime, 0.0);
    EXPECT_LE(c.lastValid, c.failureTime + 1e-12);
    EXPECT_EQ(c.object, 0);
    // the split budget ends a proof that needs more pieces the same way, whatever the min step
    CertifyOptions budget;
    budget.maxSplits = 3;
    CertifiedMotionValidator few(w.si, *w.checker, budget);
    EXPECT_EQ(few.certify(q0, q1).status, CertifyStatus::MinStepReached);
    // the margin: 1 mm is more than the segment keeps
    CertifyOptions wide;
    wide.safetyMargin = 1e-3;
    CertifiedMotionValidator strict(w.si, *w.checker, wide);
    const SegmentCertificate m = strict.certify(q0, q1);
    EXPECT_EQ(m.status, CertifyStatus::MarginViolated) << m.describe(*w.scene);
}

TEST(CertifiedMotionValidator, SafetyMarginRejectsCloseSegments)
{
    World w = World::bundled("motion_bench_maker/table");
    CertifiedMotionValidator plain(w.si, *w.checker);
    ompl::RNG rng(31);
    int tested = 0;
    while (tested < 12)
    {
        ArmVector q0, q1;
        if (!nearBoundarySegment(w, rng, 0.05, 0.1, q0, q1) || !plain.certify(q0, q1).certified())
            continue;
        // the smallest obstacle clearance along the segment (sampled)
        double minClear = 1e9;
        ompl::base::ScopedState<> s(w.space);
        for (int k = 0; k <= 20; ++k)
        {
            ArmStateSpace::copyFromArm(ArmVector(q0 + (k / 20.0) * (q1 - q0)), s.get());
            minClear = std::min(minClear, w.checker->clearance(s.get()));
        }
        if (minClear < 0.001 || minClear > 0.05)
            continue;
        ++tested;
        CertifyOptions wide;
        wide.safetyMargin = 1.5 * minClear;
        CertifiedMotionValidator strict(w.si, *w.checker, wide);
        const SegmentCertificate c = strict.certify(q0, q1);
        EXPECT_FALSE(c.certified());
        EXPECT_TRUE(c.status == CertifyStatus::MarginViolated || c.status == CertifyStatus::MinStepReached)
            << c.describe(*w.scene);
        CertifyOptions narrow;
        narrow.safetyMargin = 0.3 * minClear;
        CertifiedMotionValidator loose(w.si, *w.checker, narrow);
        EXPECT_TRUE(loose.certify(q0, q1).certified()) << loose.certify(q0, q1).describe(*w.scene);
    }
}

TEST(CertifiedMotionValidator, HandVariantsAreChecked)
{
    // The hand slides 3 cm sideways (grasp frame y); a ball on the palm axis 5 cm in front of the palm is missed by
    // the open fingers (they stand 5 cm off the axis) and hit by the half-closed ones (a variant).
    auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf());
    ArmVector q0, q1;
    q0 << 0.0, 1.0, 0.0, 1.2, 0.0, 0.6, 0.0;
    RobotData rd(*model);
    forwardKinematics(*model, rd, q0, model->openHand());
    Jacobian6 J;
    computeFrameJacobian(*model, rd, model->graspFrame(), J);
    Eigen::Matrix<double, 6, 1> v = Eigen::Matrix<double, 6, 1>::Zero();
    v.head<3>() = 0.03 * rd.X_WL[model->graspFrame()].linear().col(1);
    q1 = q0 + J.transpose() * (J * J.transpose()).ldlt().solve(v);
    Eigen::VectorXd closed = model->openHand();
    for (const char *j : {"bh_j12", "bh_j22", "bh_j32"})
        closed[model->handJointIndex(j)] = 0.4;
    model->applyMimic(closed);
    forwardKinematics(*model, rd, ArmVector(0.5 * (q0 + q1)), closed);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = rd.X_WL[model->requireLink("bh_f3_dist")] * Eigen::Vector3d(0.0, 0.0, 0.04);
    World w({singlePrimitive("Ball", ShapeSpec{ShapeType::Sphere, {0.008}}, X)});
    ASSERT_LT(denseFirstHit(*w.checker, q0, q1, 1e-4), 0.0) << "the open hand must miss the ball";
    CertifiedMotionValidator open(w.si, *w.checker);
    EXPECT_TRUE(open.certify(q0, q1).certified());
    w.checker->setHandVariants({closed});
    ASSERT_GE(denseFirstHit(*w.checker, q0, q1, 1e-4), 0.0) << "the closed hand must hit the ball";
    CertifiedMotionValidator withVariant(w.si, *w.checker);
    ASSERT_EQ(withVariant.handVariants().size(), 1u);
    const SegmentCertificate c = withVariant.certify(q0, q1);
    EXPECT_EQ(c.status, CertifyStatus::Collision) << c.describe(*w.scene);
    EXPECT_TRUE(w.model->links()[c.linkA].isHand);
    open.setHandVariants({closed});
    EXPECT_FALSE(open.certify(q0, q1).certified());
    open.setHandConfiguration(w.model->openHand());  // clears the variants
    EXPECT_TRUE(open.handVariants().empty());
    EXPECT_TRUE(open.certify(q0, q1).certified());
}

TEST(CertifiedMotionValidator, MovingHandAgreesWithDenseCheck)
{
    // Fingers closing while the arm moves, near the table: certified => free at every 2e-4 step of (arm, hand).
    World w = World::bundled("motion_bench_maker/table");
    CertifiedMotionValidator cmv(w.si, *w.checker);
    const RobotModel &model = *w.model;
    ompl::RNG rng(41);
    CollisionData cd(*w.scene);
    int segments = 0, certified = 0, collisions = 0;
    while (segments < 100)
    {
        ArmVector q0, q1;
        if (!nearBoundarySegment(w, rng, 0.005, 0.05, q0, q1))
            continue;
        Eigen::VectorXd h0 = model.openHand(), h1 = model.openHand();
        const double spread = rng.uniformReal(0.0, 1.5);
        h0[model.handJointIndex("bh_j11")] = h1[model.handJointIndex("bh_j11")] = spread;
        for (const char *j : {"bh_j12", "bh_j22", "bh_j32"})
            h1[model.handJointIndex(j)] = rng.uniformReal(0.0, 0.4);
        model.applyMimic(h0);
        model.applyMimic(h1);
        if (inCollision(*w.scene, cd, q0, h0))
            continue;
        ++segments;
        const SegmentCertificate c = cmv.certifyMovingHand(q0, q1, h0, h1);
        collisions += c.status == CertifyStatus::Collision;
        if (c.status == CertifyStatus::Collision)
        {
            const double t = c.failureTime;
            EXPECT_TRUE(inCollision(*w.scene, cd, ArmVector(q0 + t * (q1 - q0)), Eigen::VectorXd(h0 + t * (h1 - h0))));
        }
        if (!c.certified())
            continue;
        ++certified;
        const double len = std::sqrt((q1 - q0).squaredNorm() + (h1 - h0).squaredNorm());
        const int n = static_cast<int>(std::ceil(len / 2e-4));
        bool hit = false;
        for (int k = 0; k <= n && !hit; ++k)
        {
            const double t = static_cast<double>(k) / n;
            hit = inCollision(*w.scene, cd, ArmVector(q0 + t * (q1 - q0)), Eigen::VectorXd(h0 + t * (h1 - h0)));
        }
        EXPECT_FALSE(hit) << "certified moving-hand segment collides";
    }
    EXPECT_GT(certified, 20);
    EXPECT_GT(collisions, 3);
    // chords of one motion in a row (each starts where the last ended and takes its bounds there) certify as
    // they do one by one
    {
        ArmVector a, b;
        ompl::RNG rng3(43);
        while (!nearBoundarySegment(w, rng3, 0.2, 0.3, a, b))
        {
        }
        Eigen::VectorXd ha = model.openHand(), hb = ha;
        for (const char *j : {"bh_j12", "bh_j22", "bh_j32"})
            hb[model.handJointIndex(j)] = 1.0;
        model.applyMimic(hb);
        CertifiedMotionValidator chained(w.si, *w.checker), single(w.si, *w.checker);
        const int chords = 20;
        for (int k = 0; k < chords; ++k)
        {
            const double s0 = static_cast<double>(k) / chords, s1 = static_cast<double>(k + 1) / chords;
            const ArmVector qa = a + s0 * (b - a), qb = a + s1 * (b - a);
            const Eigen::VectorXd h0c = ha + s0 * (hb - ha), h1c = ha + s1 * (hb - ha);
            const CertifyStatus inChain = chained.certifyMovingHand(qa, qb, h0c, h1c).status;
            single.certifyMovingHand(b, b, hb, hb);  // another call in between: nothing to carry
            EXPECT_EQ(inChain, single.certifyMovingHand(qa, qb, h0c, h1c).status) << "chord " << k;
        }
    }
    // a fixed hand given as a "moving" one: same answer as certify()
    ArmVector a, b;
    ompl::RNG rng2(42);
    int same = 0;
    for (int k = 0; k < 30;)
    {
        if (!nearBoundarySegment(w, rng2, 0.01, 0.05, a, b))
            continue;
        ++k;
        const Eigen::VectorXd h = w.checker->handConfiguration();
        same += cmv.certify(a, b).certified() == cmv.certifyMovingHand(a, b, h, h).certified();
    }
    EXPECT_GE(same, 29);
}

TEST(CertifiedMotionValidator, AttachedObjectIsChecked)
{
    // A box held below the palm: the bare robot clears a post, the held box hits it.
    auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf());
    ArmVector q0, q1;
    q0 << -0.3, 1.0, 0.0, 1.2, 0.0, 0.6, 0.0;
    q1 = q0;
    q1[0] = 0.3;
    RobotData rd(*model);
    forwardKinematics(*model, rd, ArmVector(0.5 * (q0 + q1)), model->openHand());
    const Eigen::Isometry3d X_LS = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 0.3));
    const ShapeSpec held{ShapeType::Box, {0.05, 0.05, 0.2}};
    const int grasp = model->graspFrame();
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = (rd.X_WL[grasp] * X_LS).translation();
    World w({singlePrimitive("Post", ShapeSpec{ShapeType::Sphere, {0.03}}, X)});
    ASSERT_LT(denseFirstHit(*w.checker, q0, q1, 1e-4), 0.0) << "the robot itself must miss the post";
    CertifiedMotionValidator cmv(w.si, *w.checker);
    EXPECT_TRUE(cmv.certify(q0, q1).certified());
    cmv.attachObject("grasp_frame", held, X_LS);
    EXPECT_TRUE(cmv.hasAttachedObject());
    const SegmentCertificate c = cmv.certify(q0, q1);
    EXPECT_EQ(c.status, CertifyStatus::Collision) << c.describe(*w.scene);
    EXPECT_TRUE(c.attached);
    EXPECT_NE(c.describe(*w.scene).find("attached"), std::string::npos);
    // and with the hand moving
    const SegmentCertificate cm =
        cmv.certifyMovingHand(q0, q1, w.checker->handConfiguration(), w.checker->handConfiguration());
    EXPECT_EQ(cm.status, CertifyStatus::Collision);
    // away from the post: certified
    ArmVector far0 = q0, far1 = q1;
    far0[1] = far1[1] = 0.2;
    EXPECT_TRUE(cmv.certify(far0, far1).certified()) << cmv.certify(far0, far1).describe(*w.scene);
    cmv.detachObject();
    EXPECT_TRUE(cmv.certify(q0, q1).certified());
    // shapes add up: a harmless ball at the grasp frame, then the box
    cmv.attachObject("grasp_frame", ShapeSpec{ShapeType::Sphere, {0.01}}, Eigen::Isometry3d::Identity());
    EXPECT_TRUE(cmv.certify(q0, q1).certified());
    cmv.attachObject("grasp_frame", held, X_LS);
    EXPECT_EQ(cmv.certify(q0, q1).status, CertifyStatus::Collision);
    cmv.detachObject();
    EXPECT_FALSE(cmv.hasAttachedObject());
}

TEST(CertifiedMotionValidator, HeldObjectAgreesWithInCollisionHolding)
{
    // The table scene plus a box held in the hand (AttachedObject): certified segments are free for
    // inCollisionHolding() at every 1e-4 rad, with and without the supports checked.
    const Scene sc = loadScene(ompl_grasp_test::sourcePath("scenes/motion_bench_maker/table.yaml"));
    RobotModelOptions opt;
    opt.X_WB = sc.basePose->toIsometry();
    auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf(), opt);
    ArmVector qHold;
    qHold << 0.0, 0.9, 0.0, 1.3, 0.0, 0.6, 0.0;
    RobotData rd(*model);
    forwardKinematics(*model, rd, qHold, model->openHand());
    std::vector<SceneObject> objects = sc.objects;
    const Eigen::Isometry3d X_WG = rd.X_WL[model->graspFrame()];
    objects.push_back(singlePrimitive("Held", ShapeSpec{ShapeType::Box, {0.05, 0.05, 0.2}}, X_WG));
    CollisionSceneOptions so;
    so.objectModes["Held"] = ObjectMode::Ignored;  // the robot's own checks skip it; the attachment checks it
    auto scene = std::make_shared<CollisionScene>(model, objects, so);
    World w(model, scene);
    ASSERT_TRUE(w.checker->isValid(qHold));
    CollisionData cd(*scene);
    const AttachedObject held =
        attachObject(*scene, cd, scene->objectIndex("Held"), model->graspFrame(), qHold, model->openHand());
    ASSERT_TRUE(held.valid());
    ASSERT_FALSE(inCollisionHolding(*scene, cd, held, qHold, model->openHand(), true));
    for (const bool checkSupports : {true, false})
    {
        CertifiedMotionValidator cmv(w.si, *w.checker);
        cmv.attachObject(held, checkSupports);
        ompl::RNG rng(checkSupports ? 91 : 92);
        int segments = 0, certified = 0, collisions = 0, withHeld = 0;
        while (segments < 80)
        {
            ArmVector d;
            for (int i = 0; i < kArmDof; ++i)
                d[i] = rng.gaussian01();
            const ArmVector q0 = qHold + rng.uniformReal(0.0, 0.3) * d.normalized();
            for (int i = 0; i < kArmDof; ++i)
                d[i] = rng.gaussian01();
            const ArmVector q1 = q0 + rng.uniformReal(0.02, 0.3) * d.normalized();
            if (!model->withinArmLimits(q0) || !model->withinArmLimits(q1) ||
                inCollisionHolding(*scene, cd, held, q0, model->openHand(), checkSupports))
                continue;
            ++segments;
            const SegmentCertificate c = cmv.certify(q0, q1);
            collisions += c.status == CertifyStatus::Collision;
            withHeld += c.status == CertifyStatus::Collision && c.attached;
            if (!c.certified())
                continue;
            ++certified;
            const int n = static_cast<int>(std::ceil((q1 - q0).norm() / 1e-4));
            bool hit = false;
            for (int k = 0; k <= n && !hit; ++k)
                hit = inCollisionHolding(*scene, cd, held, ArmVector(q0 + (static_cast<double>(k) / n) * (q1 - q0)),
                                         model->openHand(), checkSupports);
            EXPECT_FALSE(hit) << "certified segment collides while holding";
        }
        EXPECT_GT(certified, 10);
        EXPECT_GT(withHeld, 0) << collisions << " collisions, none of the held object";
        std::cout << segments << " segments, " << certified << " certified, " << collisions << " collisions, " << withHeld << " of the held object\n";
    }
    CertifiedMotionValidator cmv(w.si, *w.checker);
    AttachedObject bad = held;
    bad.X_LS.clear();
    EXPECT_ERROR_MATCHES(cmv.attachObject(bad), "geometries and 0 poses");
    bad = held;
    bad.mayTouch.resize(3);
    EXPECT_ERROR_MATCHES(cmv.attachObject(bad), "mayTouch");
    EXPECT_ERROR_MATCHES(cmv.attachObject(AttachedObject()), "invalid AttachedObject");
}

TEST(CertifiedMotionValidator, ThreadSafeAndDeterministic)
{
    World w = World::bundled("motion_bench_maker/bookshelf_small");
    CertifiedMotionValidator cmv(w.si, *w.checker);
    ompl::RNG rng(51);
    std::vector<std::pair<ArmVector, ArmVector>> segs;
    while (segs.size() < 200)
    {
        ArmVector a, b;
        if (nearBoundarySegment(w, rng, 0.01, 0.3, a, b))
            segs.emplace_back(a, b);
    }
    std::vector<int> reference;
    for (const auto &s : segs)
        reference.push_back(static_cast<int>(cmv.certify(s.first, s.second).status));
    std::vector<std::vector<int>> results(3);
    std::vector<std::thread> threads;
    for (int t = 0; t < 3; ++t)
        threads.emplace_back([&, t] {
            for (const auto &s : segs)
                results[t].push_back(static_cast<int>(cmv.certify(s.first, s.second).status));
        });
    for (auto &t : threads)
        t.join();
    for (const auto &r : results)
        EXPECT_EQ(r, reference);
    EXPECT_EQ(cmv.stats().segments, 4 * segs.size());
}

TEST(CertifiedMotionValidator, StatisticsAddUp)
{
    World w = World::bundled("motion_bench_maker/table");
    CertifiedMotionValidator cmv(w.si, *w.checker);
    ompl::RNG rng(61);
    CertifyStats sum;
    for (int k = 0; k < 100;)
    {
        ArmVector a, b;
        if (!nearBoundarySegment(w, rng, 0.01, 0.2, a, b))
            continue;
        ++k;
        const SegmentCertificate c = cmv.certify(a, b);
        EXPECT_EQ(c.stats.segments, 1u);
        EXPECT_GE(c.stats.states, 2u);
        sum += c.stats;
    }
    const CertifyStats s = cmv.stats();
    EXPECT_EQ(s.segments, 100u);
    EXPECT_EQ(s.certified + s.collisions + s.marginViolations + s.minStepReached + s.invalidStates, 100u);
    EXPECT_EQ(s.states, sum.states);
    EXPECT_EQ(s.distanceQueries, sum.distanceQueries);
    EXPECT_GT(s.distanceQueries, 0u);
    EXPECT_GT(s.cheapBounds, 0u);
    EXPECT_GE(s.contacts, s.collisions);
    cmv.resetStats();
    EXPECT_EQ(cmv.stats().segments, 0u);
    EXPECT_EQ(cmv.stats().states, 0u);
}

TEST(CertifiedMotionValidator, PlugsIntoSimpleSetup)
{
    // BiGraspRRT on the table scene with every motion certified; the solution path certifies as a whole.
    ompl::RNG::setSeed(3);
    ompl_grasp::GraspProblem::Config cfg;
    cfg.robot = ompl_grasp_test::robotUrdf();
    cfg.scene = ompl_grasp_test::sourcePath("scenes/motion_bench_maker/table.yaml");
    ompl_grasp::GraspProblem problem(cfg);
    auto &ss = problem.simpleSetup();
    auto si = ss.getSpaceInformation();
    auto cmv = std::make_shared<CertifiedMotionValidator>(si, *problem.validityChecker());
    si->setMotionValidator(cmv);
    ss.setPlanner(std::make_shared<ompl_grasp::BiGraspRRT>(si));
    ASSERT_EQ(ss.solve(10.0), ompl::base::PlannerStatus::EXACT_SOLUTION);
    EXPECT_EQ(si->getMotionValidator().get(), cmv.get());
    EXPECT_GT(cmv->getCheckedMotionCount(), 0u);
    const auto &path = *ss.getProblemDefinition()->getSolutionPath()->as<ompl::geometric::PathGeometric>();
    const PathCertificate pc = cmv->certifyPath(path);
    EXPECT_TRUE(pc.certified) << pc.describe(*problem.collisionScene());
    EXPECT_GT(cmv->stats().segments, 0u);
}
