/* Convex polyhedron targets (scene type convex_polyhedron): planned with the polyhedron rules, contacts on the hull. */
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "ompl_grasp/goals/GraspTarget.h"
#include "ompl_grasp/goals/Primitive.h"
#include "ompl_grasp/ompl_plugins/BiGraspRRT.h"
#include "ompl_grasp/ompl_plugins/GraspProblem.h"
#include "../bundled_scenes.h"

using namespace ompl_grasp;
using ompl_grasp_test::iterationBudget;

namespace
{
    constexpr long kBudget = 5000;  // termination-condition evaluations, as tests/ompl_plugins/test_planners.cpp

    class PolyhedronScene : public ::testing::TestWithParam<const char *>
    {
    };
}  // namespace

TEST_P(PolyhedronScene, BiGraspRRTPlansGraspsWithContactsOnTheHull)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    for (int seed = 1; seed <= 2; ++seed)
    {
        ompl::RNG::setSeed(seed);
        GraspProblem problem(ompl_grasp_test::sceneConfig(GetParam()));
        const auto &region = problem.goalRegion();
        ASSERT_EQ(region->primitive()->type(), ShapeType::ConvexPolyhedron);
        problem.simpleSetup().setPlanner(std::make_shared<BiGraspRRT>(problem.spaceInformation()));
        ASSERT_EQ(problem.simpleSetup().solve(iterationBudget(kBudget)), ompl::base::PlannerStatus::EXACT_SOLUTION)
            << GetParam() << " seed " << seed << ": " << region->failureReason();
        const GraspResult &g = problem.graspResult();
        ASSERT_TRUE(g.valid) << g.reason;
        EXPECT_TRUE(g.forceClosure);
        ASSERT_GE(g.contacts.size(), 2u);
        const Eigen::Isometry3d X_OW = region->targetPose().inverse();
        for (const Contact &c : g.contacts)
        {
            EXPECT_LT(std::abs(region->primitive()->signedDistance(X_OW * c.position)), 1e-3) << GetParam();
            EXPECT_NEAR(c.normal.norm(), 1.0, 1e-6);
        }
        EXPECT_EQ(region->ruleName(region->grasp(0).rule).rfind("polyhedron_", 0), 0u)
            << region->ruleName(region->grasp(0).rule);
    }
}

INSTANTIATE_TEST_SUITE_P(Polyhedra, PolyhedronScene, ::testing::ValuesIn(ompl_grasp_test::kPolyhedronScenes),
                         [](const ::testing::TestParamInfo<const char *> &info) { return std::string(info.param); });
