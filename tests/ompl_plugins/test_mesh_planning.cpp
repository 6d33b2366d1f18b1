/* Planning with mesh obstacles (issue 14): the table scene with an obstacle given as a mesh, the bundled
   scenes/mesh_obstacle_table.yaml, a mesh as the target, and the refusal of a plane target. */
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/ompl_plugins/BiGraspRRT.h"
#include "ompl_grasp/ompl_plugins/GraspProblem.h"
#include "ompl_grasp/validity/CollisionScene.h"
#include "ompl_grasp/validity/Scene.h"
#include "../bundled_scenes.h"

using namespace ompl_grasp;
using ompl_grasp_test::iterationBudget;

namespace
{
    constexpr long kBudget = 5000;  // termination-condition evaluations, as tests/ompl_plugins/test_planners.cpp

    /// The 0.25 m cube as 8 vertices and 12 triangles, centred at its frame's origin.
    TriangleMesh cubeMesh(double side)
    {
        TriangleMesh m;
        for (int k = 0; k < 8; ++k)
            m.vertices.emplace_back((k & 1) ? side / 2 : -side / 2, (k & 2) ? side / 2 : -side / 2,
                                    (k & 4) ? side / 2 : -side / 2);
        const int faces[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                                  {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
        for (const auto &f : faces)
            m.triangles.emplace_back(f[0], f[1], f[2]);
        return m;
    }

    /** Plans with BiGraspRRT (seed) and checks the path: valid states and motions, and, interpolated every ~5 mrad,
        no collision with any obstacle of the scene (the target ignored, it is touched at the end). */
    void planAndCheck(const GraspProblem::Config &cfg, int seed)
    {
        ompl::RNG::setSeed(seed);
        GraspProblem problem(cfg);
        auto planner = std::make_shared<BiGraspRRT>(problem.spaceInformation());
        problem.simpleSetup().setPlanner(planner);
        ASSERT_EQ(problem.simpleSetup().solve(iterationBudget(kBudget)), ompl::base::PlannerStatus::EXACT_SOLUTION)
            << "seed " << seed;
        auto &path = problem.simpleSetup().getSolutionPath();
        const auto si = problem.spaceInformation();
        for (std::size_t i = 0; i < path.getStateCount(); ++i)
            EXPECT_TRUE(si->isValid(path.getState(i))) << "state " << i;
        for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
            EXPECT_TRUE(si->checkMotion(path.getState(i), path.getState(i + 1))) << "motion " << i;
        EXPECT_TRUE(problem.graspResult().valid) << problem.graspResult().reason;

        const auto scene = problem.collisionScene()->withObjectMode(problem.config().target, ObjectMode::Ignored);
        CollisionData cd(*scene);
        const Eigen::VectorXd hand = problem.validityChecker()->handConfiguration();
        for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
        {
            const ArmVector a = ArmStateSpace::toArm(path.getState(i)), b = ArmStateSpace::toArm(path.getState(i + 1));
            const int steps = std::max(1, static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / 0.005)));
            for (int k = 0; k <= steps; ++k)
            {
                const ArmVector q = a + (b - a) * (static_cast<double>(k) / steps);
                CollisionReport report;
                // the last state holds the grasp: its hand is checked by the goal region, with the grasp's hand
                if (i + 2 == path.getStateCount() && k == steps)
                    continue;
                EXPECT_FALSE(inCollision(*scene, cd, q, hand, &report))
                    << "segment " << i << " step " << k << ": " << report.describe(*scene);
            }
        }
    }
}  // namespace

TEST(MeshPlanning, TableWithTheCubeAsAMeshPlansCollisionFree)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    Scene scene = loadScene(ompl_grasp_test::sourcePath("scenes/motion_bench_maker/table.yaml"));
    bool replaced = false;
    for (SceneObject &o : scene.objects)
        if (o.id == "Cube")
        {
            ASSERT_EQ(o.primitives.size(), 1u);
            SceneMesh m;
            m.mesh = std::make_shared<const TriangleMesh>(cubeMesh(o.primitives[0].shape.dimensions[0]));
            m.X_WM = o.primitives[0].X_WS;
            o.primitives.clear();
            o.meshes.push_back(m);
            replaced = true;
        }
    ASSERT_TRUE(replaced);
    GraspProblem::Config cfg = ompl_grasp_test::sceneConfig("motion_bench_maker/table");
    cfg.scene = ompl_grasp_test::writeTemp("table_cube_mesh.yaml", sceneToYaml(scene));
    {
        GraspProblem problem(cfg);
        const auto &objs = problem.collisionScene()->objectGeometries();
        EXPECT_EQ(std::count_if(objs.begin(), objs.end(),
                                [](const ObjectGeometry &g) { return g.kind == ObjectGeometryKind::Mesh; }),
                  1);
    }
    for (int seed = 1; seed <= 2; ++seed)
        planAndCheck(cfg, seed);
}

TEST(MeshPlanning, BundledMeshObstacleTablePlans)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    planAndCheck(ompl_grasp_test::sceneConfig("mesh_obstacle_table"), 1);
}

TEST(MeshPlanning, MeshTargetIsAbstractedPlaneTargetIsRefused)
{
    Scene scene = loadScene(ompl_grasp_test::sourcePath("scenes/mesh_obstacle_table.yaml"));
    GraspProblem::Config cfg = ompl_grasp_test::sceneConfig("mesh_obstacle_table");
    cfg.target = "Bracket";
    {
        // the non-convex L: its two plates, each a box part with its own approach rules (across the 5 cm plate)
        GraspProblem problem(cfg);
        EXPECT_TRUE(problem.goalRegion()->graspTarget()->isMesh());
        EXPECT_EQ(problem.goalRegion()->approachPartCount(), 2u) << problem.goalRegion()->graspTarget()->describe();
        problem.simpleSetup().setPlanner(std::make_shared<BiGraspRRT>(problem.spaceInformation()));
        ompl::RNG::setSeed(1);
        EXPECT_EQ(problem.simpleSetup().solve(iterationBudget(kBudget)), ompl::base::PlannerStatus::EXACT_SOLUTION)
            << problem.goalRegion()->failureReason();
    }
    SceneObject floor;
    floor.id = "Floor";
    floor.planes.push_back(ScenePlane{});
    scene.objects.push_back(floor);
    cfg.scene = ompl_grasp_test::writeTemp("mesh_table_floor.yaml", sceneToYaml(scene));
    cfg.target = "Floor";
    EXPECT_ERROR_MATCHES(GraspProblem problem(cfg), "target 'Floor' is a plane");
}
