/* Mesh grasp targets (issue 14): approach rules from the abstraction, contacts on the real surface, the bounds the
   goal region uses, and the refusal of what cannot be a target. */
#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/goals/GraspTarget.h"
#include "ompl_grasp/ompl_plugins/BiGraspRRT.h"
#include "ompl_grasp/ompl_plugins/GraspProblem.h"
#include "ompl_grasp/validity/Scene.h"
#include "../bundled_scenes.h"

using namespace ompl_grasp;
using ompl_grasp_test::iterationBudget;

namespace
{
    constexpr long kBudget = 5000;  // termination-condition evaluations, as tests/ompl_plugins/test_planners.cpp

    /** Distance from p to triangle abc (Ericson, Real-Time Collision Detection, 5.1.5: Voronoi regions). */
    double pointTriangleDistance(const Eigen::Vector3d &p, const Eigen::Vector3d &a, const Eigen::Vector3d &b,
                                 const Eigen::Vector3d &c)
    {
        const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
        const double d1 = ab.dot(ap), d2 = ac.dot(ap);
        if (d1 <= 0 && d2 <= 0)
            return (p - a).norm();
        const Eigen::Vector3d bp = p - b;
        const double d3 = ab.dot(bp), d4 = ac.dot(bp);
        if (d3 >= 0 && d4 <= d3)
            return (p - b).norm();
        const double vc = d1 * d4 - d3 * d2;
        if (vc <= 0 && d1 >= 0 && d3 <= 0)
            return (p - (a + ab * (d1 / (d1 - d3)))).norm();
        const Eigen::Vector3d cp = p - c;
        const double d5 = ab.dot(cp), d6 = ac.dot(cp);
        if (d6 >= 0 && d5 <= d6)
            return (p - c).norm();
        const double vb = d5 * d2 - d1 * d6;
        if (vb <= 0 && d2 >= 0 && d6 <= 0)
            return (p - (a + ac * (d2 / (d2 - d6)))).norm();
        const double va = d3 * d6 - d5 * d4;
        if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
            return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
        const double denom = 1.0 / (va + vb + vc);
        return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
    }

    /** Distance (m) of the world point p from the surface of the object's meshes (brute force). */
    double distanceToMeshes(const SceneObject &o, const Eigen::Vector3d &p)
    {
        double best = std::numeric_limits<double>::infinity();
        for (const SceneMesh &m : o.meshes)
            for (const Eigen::Vector3i &t : m.mesh->triangles)
                best = std::min(best, pointTriangleDistance(p, m.X_WM * m.mesh->vertices[t[0]],
                                                            m.X_WM * m.mesh->vertices[t[1]],
                                                            m.X_WM * m.mesh->vertices[t[2]]));
        return best;
    }

    class BundledMeshTarget : public ::testing::TestWithParam<const char *>
    {
    };
}  // namespace

TEST_P(BundledMeshTarget, PlansWithContactsOnTheRealSurface)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    for (int seed = 1; seed <= 2; ++seed)
    {
        ompl::RNG::setSeed(seed);
        GraspProblem problem(ompl_grasp_test::sceneConfig(std::string("mesh_targets/") + GetParam()));
        const auto &region = problem.goalRegion();
        ASSERT_TRUE(region->graspTarget()->isMesh());
        EXPECT_NE(region->graspTarget()->describe().find("mesh of"), std::string::npos);
        ASSERT_GE(region->approachPartCount(), 1u);
        problem.simpleSetup().setPlanner(std::make_shared<BiGraspRRT>(problem.spaceInformation()));
        ASSERT_EQ(problem.simpleSetup().solve(iterationBudget(kBudget)), ompl::base::PlannerStatus::EXACT_SOLUTION)
            << GetParam() << " seed " << seed << ": " << region->failureReason();
        const GraspResult &g = problem.graspResult();
        ASSERT_TRUE(g.valid) << g.reason;
        ASSERT_GE(g.contacts.size(), 2u);
        const SceneObject &object = problem.collisionScene()->objects()[region->targetIndex()];
        for (const Contact &c : g.contacts)
        {
            // on the mesh itself (not on a fitted primitive), the normal a unit vector into the object
            EXPECT_LT(distanceToMeshes(object, c.position), 1e-3) << GetParam() << " seed " << seed;
            EXPECT_NEAR(c.normal.norm(), 1.0, 1e-6);
        }
        EXPECT_FALSE(region->ruleName(region->grasp(0).rule).empty());
        EXPECT_EQ(region->ruleName(region->grasp(0).rule).rfind("part ", 0), 0u);
    }
}

INSTANTIATE_TEST_SUITE_P(MeshTargets, BundledMeshTarget,
                         ::testing::Values("mug", "bottle", "soap", "scanned_can", "juice_box_points", "box_mug",
                                           "shelf_bottle"));

TEST(MeshTargets, APointCloudCollidesAsTheConvexPolyhedronOfItsHull)
{
    // the hull of a points_file is convex: FCL's convex GJK instead of a triangle BVH (plan time, docs/BENCHMARKS.md)
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    GraspProblem cloud(ompl_grasp_test::sceneConfig("mesh_targets/juice_box_points"));
    const int target = cloud.goalRegion()->targetIndex();
    int parts = 0;
    for (const ObjectGeometry &g : cloud.collisionScene()->objectGeometries())
        if (g.object == target)
        {
            ++parts;
            EXPECT_EQ(g.kind, ObjectGeometryKind::Primitive);
            EXPECT_EQ(g.shape.type, ShapeType::ConvexPolyhedron);
        }
    EXPECT_EQ(parts, 1);
    // a mesh file keeps its exact triangles
    GraspProblem mug(ompl_grasp_test::sceneConfig("mesh_targets/mug"));
    for (const ObjectGeometry &g : mug.collisionScene()->objectGeometries())
    {
        if (g.object == mug.goalRegion()->targetIndex())
        {
            EXPECT_EQ(g.kind, ObjectGeometryKind::Mesh);
        }
    }
}

TEST(MeshTargets, DistanceBoundIsBelowTheTrueDistance)
{
    Scene scene = loadScene(ompl_grasp_test::sourcePath("scenes/mesh_targets/mug.yaml"));
    const SceneObject &mug = scene.object("Mug");
    const GraspTargetPtr t = GraspTarget::create(mug, AbstractionOptions(), "test");
    ompl::RNG rng(3);
    const Eigen::Vector3d c = t->centerOfMass();
    int outside = 0;
    for (int i = 0; i < 300; ++i)
    {
        const Eigen::Vector3d p = c + Eigen::Vector3d(rng.uniformReal(-0.12, 0.12), rng.uniformReal(-0.12, 0.12),
                                                      rng.uniformReal(-0.12, 0.12));
        const double bound = t->distanceLowerBound(p), d = distanceToMeshes(mug, p);
        EXPECT_LE(bound, d + 1e-9) << p.transpose();
        outside += bound > 0.0;
    }
    EXPECT_GT(outside, 100);  // the bound is not trivially <= 0
    EXPECT_LT(t->distanceLowerBound(c), 0.0);
    EXPECT_GT(t->characteristicLength(), 0.05);
    EXPECT_LT(t->characteristicLength(), 0.1);
    ASSERT_TRUE(t->abstraction().has_value());
    EXPECT_THROW(t->inwardNormal(c), Error);
}

TEST(MeshTargets, PrimitiveTargetIsUnchanged)
{
    Scene scene = loadScene(ompl_grasp_test::sourcePath("scenes/motion_bench_maker/table.yaml"));
    const GraspTargetPtr t = GraspTarget::create(scene.object("Can1"), AbstractionOptions(), "test");
    EXPECT_FALSE(t->isMesh());
    ASSERT_EQ(t->approachParts().size(), 1u);
    EXPECT_EQ(t->approachParts()[0].source, "primitive");
    EXPECT_NEAR(t->distanceLowerBound(Eigen::Vector3d(0.85, 0, 0.8)), -0.03, 1e-12);
    EXPECT_TRUE(t->inwardNormal(Eigen::Vector3d(0.9, 0, 0.8)).isApprox(-Eigen::Vector3d::UnitX()));
}

TEST(MeshTargets, BadTargetsAreRefusedNamingThem)
{
    Scene scene = loadScene(ompl_grasp_test::sourcePath("scenes/mesh_targets/soap.yaml"));
    SceneObject mixed = scene.object("Soap");
    mixed.id = "Mixed";
    mixed.primitives.push_back(scene.object("Cube").primitives[0]);
    EXPECT_ERROR_MATCHES(GraspTarget::create(mixed, AbstractionOptions(), "who"),
                         "who: target 'Mixed' mixes primitives and meshes");
    SceneObject two = scene.object("Cube");
    two.id = "Two";
    two.primitives.push_back(two.primitives[0]);
    EXPECT_ERROR_MATCHES(GraspTarget::create(two, AbstractionOptions(), "who"),
                         "target 'Two' must be a single primitive, it has 2 primitives");
    SceneObject flat = scene.object("Soap");
    flat.id = "Flat";
    auto m = std::make_shared<TriangleMesh>(*flat.meshes[0].mesh);
    for (Eigen::Vector3d &v : m->vertices)
        v.z() = 0.0;  // coplanar: nothing to abstract
    flat.meshes[0].mesh = m;
    EXPECT_ERROR_MATCHES(GraspTarget::create(flat, AbstractionOptions(), "who"), "who: target 'Flat': .*coplanar");
    AbstractionOptions bad;
    bad.maxParts = 0;
    EXPECT_ERROR_MATCHES(GraspTarget::create(scene.object("Soap"), bad, "who"), "maxParts");
}
