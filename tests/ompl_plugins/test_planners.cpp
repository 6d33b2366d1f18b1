#include <atomic>
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/tools/multiplan/ParallelPlan.h>
#include <ompl/util/Console.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/ompl_plugins/BiGraspRRT.h"
#include "ompl_grasp/ompl_plugins/GraspProblem.h"
#include "ompl_grasp/ompl_plugins/GraspRRT.h"
#include "../bundled_scenes.h"

using namespace ompl_grasp;
using ompl_grasp_test::iterationBudget;

namespace
{
    /* Planning budgets in termination-condition evaluations (ompl_grasp_test::iterationBudget), not seconds, so each
       seeded run ends the same way on any machine and in the sanitized build. BiGraspRRT's runs below need at most
       ~300, GraspRRT's up to 32.6k (the cone, seed 1; the boxes' first seeds fail, their second need 4.7k / 13.5k). */
    constexpr long kBiGraspRRTBudget = 5000;
    constexpr long kGraspRRTBudget = 60000;

    template <typename P>
    std::shared_ptr<P> makePlanner(GraspProblem &problem)
    {
        auto planner = std::make_shared<P>(problem.spaceInformation());
        problem.simpleSetup().setPlanner(planner);
        return planner;
    }

    /** Every state and motion valid; the path ends in a stored, re-validated force-closure grasp. */
    void expectValidGraspPath(GraspProblem &problem)
    {
        auto &ss = problem.simpleSetup();
        ASSERT_TRUE(ss.haveExactSolutionPath());
        auto &path = ss.getSolutionPath();
        auto si = ss.getSpaceInformation();
        ASSERT_GE(path.getStateCount(), 2u);
        for (std::size_t i = 0; i < path.getStateCount(); ++i)
            EXPECT_TRUE(si->isValid(path.getState(i))) << "state " << i;
        for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
            EXPECT_TRUE(si->checkMotion(path.getState(i), path.getState(i + 1))) << "motion " << i;
        const GraspResult r = problem.graspResult();
        EXPECT_TRUE(r.valid) << r.reason;
        EXPECT_TRUE(r.forceClosure);
        EXPECT_GE(r.contacts.size(), 3u);
        EXPECT_GT(r.quality, 0.0);
        EXPECT_LT((ArmStateSpace::toArm(path.getStates().front()) - problem.startState()).norm(), 1e-12);
    }

}  // namespace

class PlannersOnScene : public ::testing::TestWithParam<const char *>
{
protected:
    void SetUp() override
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    }
};

TEST_P(PlannersOnScene, BiGraspRRTFindsValidGrasps)
{
    for (int seed = 1; seed <= 3; ++seed)
    {
        ompl::RNG::setSeed(seed);
        GraspProblem problem(ompl_grasp_test::sceneConfig(GetParam()));
        makePlanner<BiGraspRRT>(problem);
        ASSERT_EQ(problem.simpleSetup().solve(iterationBudget(kBiGraspRRTBudget)), ompl::base::PlannerStatus::EXACT_SOLUTION)
            << "seed " << seed;
        expectValidGraspPath(problem);
    }
}

TEST_P(PlannersOnScene, GraspRRTFindsValidGrasps)
{
    // GraspRRT is slow to find a grasp on some scenes: one of two seeds must succeed (the second runs only if needed)
    int solved = 0;
    for (int seed = 1; seed <= 2 && solved == 0; ++seed)
    {
        ompl::RNG::setSeed(seed);
        GraspProblem problem(ompl_grasp_test::sceneConfig(GetParam()));
        makePlanner<GraspRRT>(problem);
        if (problem.simpleSetup().solve(iterationBudget(kGraspRRTBudget)) != ompl::base::PlannerStatus::EXACT_SOLUTION)
            continue;
        ++solved;
        expectValidGraspPath(problem);
    }
    EXPECT_GE(solved, 1);
}

INSTANTIATE_TEST_SUITE_P(BundledScenes, PlannersOnScene, ::testing::ValuesIn(ompl_grasp_test::kBundledScenes),
                         [](const ::testing::TestParamInfo<const char *> &info) {
                             std::string n = info.param;
                             for (auto &c : n)
                                 if (c == '/')
                                     c = '_';
                             return n;
                         });

template <typename P>
std::vector<ArmVector> solvePath(int seed, long budget)
{
    ompl::RNG::setSeed(seed);
    GraspProblem problem(ompl_grasp_test::sceneConfig("motion_bench_maker/table"));
    makePlanner<P>(problem);
    EXPECT_EQ(problem.simpleSetup().solve(iterationBudget(budget)), ompl::base::PlannerStatus::EXACT_SOLUTION);
    std::vector<ArmVector> out;
    if (problem.simpleSetup().haveExactSolutionPath())
        for (auto *s : problem.simpleSetup().getSolutionPath().getStates())
            out.push_back(ArmStateSpace::toArm(s));
    return out;
}

TEST(Planners, SameSeedSamePath)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    const auto a = solvePath<BiGraspRRT>(5, kBiGraspRRTBudget), b = solvePath<BiGraspRRT>(5, kBiGraspRRTBudget);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
        EXPECT_EQ(a[i], b[i]);
    const auto c = solvePath<GraspRRT>(6, kGraspRRTBudget), d = solvePath<GraspRRT>(6, kGraspRRTBudget);
    ASSERT_EQ(c.size(), d.size());
    for (std::size_t i = 0; i < c.size(); ++i)
        EXPECT_EQ(c[i], d[i]);
}

TEST(Planners, ClearThenSolveAgain)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(3);
    GraspProblem problem(ompl_grasp_test::sceneConfig("shape_cylinder"));
    auto planner = makePlanner<BiGraspRRT>(problem);
    auto &ss = problem.simpleSetup();
    ASSERT_TRUE(ss.solve(iterationBudget(kBiGraspRRTBudget)));
    ompl::base::PlannerData pd(ss.getSpaceInformation());
    planner->getPlannerData(pd);
    EXPECT_GT(pd.numVertices(), 1u);
    EXPECT_EQ(pd.properties.count("time_rrt REAL"), 1u);
    EXPECT_EQ(pd.properties.count("grasp_attempts INTEGER"), 1u);
    EXPECT_GE(std::stol(pd.properties["goal_roots INTEGER"]), 1);
    EXPECT_GT(std::stod(pd.properties["grasp_quality REAL"]), 0.0);
    problem.clear();
    EXPECT_EQ(problem.goalRegion()->graspCount(), 0u);
    EXPECT_EQ(planner->timing().goalRoots, 0);
    ASSERT_TRUE(ss.solve(iterationBudget(kBiGraspRRTBudget)));
    expectValidGraspPath(problem);
    // GraspRRT too
    auto g = makePlanner<GraspRRT>(problem);
    problem.clear();
    ASSERT_TRUE(ss.solve(iterationBudget(kGraspRRTBudget)));
    expectValidGraspPath(problem);
    g->clear();
    problem.clear();
    ASSERT_TRUE(ss.solve(iterationBudget(kGraspRRTBudget)));
    expectValidGraspPath(problem);
}

TEST(Planners, ParallelPlanWithTwoInstances)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(4);
    GraspProblem problem(ompl_grasp_test::sceneConfig("motion_bench_maker/table"));
    auto &ss = problem.simpleSetup();
    ss.setup();
    ompl::tools::ParallelPlan pp(ss.getProblemDefinition());
    pp.addPlanner(std::make_shared<BiGraspRRT>(ss.getSpaceInformation()));
    pp.addPlanner(std::make_shared<BiGraspRRT>(ss.getSpaceInformation()));
    const auto status = pp.solve(iterationBudget(2 * kBiGraspRRTBudget), 1, 2, false);  // both threads count
    ASSERT_EQ(status, ompl::base::PlannerStatus::EXACT_SOLUTION);
    expectValidGraspPath(problem);
}

TEST(Planners, ParametersBySetParam)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    // seeded before the problem creates its generators (set later, the seed does not take: the run was random, and
    // in 1 of 40 runs the approach to the ball, valid with its circle preshape, clipped it with the travel hand that
    // checkMotion() uses)
    ompl::RNG::setSeed(2);
    GraspProblem problem(ompl_grasp_test::sceneConfig("shape_sphere"));
    auto p = makePlanner<BiGraspRRT>(problem);
    EXPECT_TRUE(p->params().setParam("new_goal_probability", "0.3"));
    EXPECT_DOUBLE_EQ(p->getNewGoalProbability(), 0.3);
    EXPECT_TRUE(p->params().setParam("scorer", "harada"));
    EXPECT_EQ(p->getScorer(), "harada");
    EXPECT_TRUE(p->params().setParam("approach_step_rotation", "5"));
    EXPECT_NEAR(p->getApproachStepRotation(), 5.0, 1e-12);
    for (const char *name : {"range", "grasp_probability", "new_goal_probability", "approach_step_translation",
                             "approach_step_rotation", "max_approach_steps", "min_quality", "min_contacts", "scorer"})
        EXPECT_TRUE(p->params().hasParam(name)) << name;
    EXPECT_FALSE(p->params().setParam("scorer", "best"));  // invalid value is refused
    EXPECT_EQ(p->getScorer(), "harada");
    ASSERT_TRUE(problem.simpleSetup().solve(iterationBudget(kBiGraspRRTBudget)));
    expectValidGraspPath(problem);
    EXPECT_EQ(problem.goalRegion()->options().scorer, "harada");
}

TEST(Planners, ConfigScorerKeptWhenParamNotSet)
{
    // The planner's acceptance parameters are only imposed when set; otherwise the region's own scorer
    // (GraspProblem::Config::goal) stays, and the planner and the result report it.
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    for (const char *scorer : {"lp", "harada"})
    {
        auto cfg = ompl_grasp_test::sceneConfig("shape_cylinder");
        cfg.goal.scorer = scorer;
        cfg.goal.grasp.minContacts = 4;
        GraspProblem problem(cfg);
        auto p = makePlanner<BiGraspRRT>(problem);
        ompl::RNG::setSeed(3);
        EXPECT_TRUE(problem.simpleSetup().solve(iterationBudget(kBiGraspRRTBudget)));
        EXPECT_EQ(problem.goalRegion()->options().scorer, scorer);
        EXPECT_EQ(p->getScorer(), scorer);
        EXPECT_EQ(p->getMinContacts(), 4);
        EXPECT_EQ(problem.graspResult().scorer, scorer);
    }
}

TEST(Planners, UnsupportedGoal)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    GraspProblem problem(ompl_grasp_test::sceneConfig("shape_sphere"));
    auto &ss = problem.simpleSetup();
    auto si = ss.getSpaceInformation();
    // a plain goal state: GraspRRT refuses it in setup, BiGraspRRT plans to it (goal-forest RRT-Connect)
    ompl::base::ScopedState<> goalState(si->getStateSpace());
    ArmVector q;
    q << 0.3, -0.5, 0, 1.5, 0, 0.5, 0;
    ArmStateSpace::copyFromArm(q, goalState.get());
    ASSERT_TRUE(si->isValid(goalState.get()));
    ss.setGoalState(goalState);
    ss.setPlanner(std::make_shared<GraspRRT>(si));
    EXPECT_ERROR_MATCHES(ss.setup(), "GraspRRT: the goal must be an ompl_grasp::GraspGoalRegion");
    ss.setPlanner(std::make_shared<BiGraspRRT>(si));
    ASSERT_EQ(ss.solve(iterationBudget(kBiGraspRRTBudget)), ompl::base::PlannerStatus::EXACT_SOLUTION);
    auto &path = ss.getSolutionPath();
    EXPECT_LT(si->distance(path.getStates().back(), goalState.get()), 1e-9);
    EXPECT_TRUE(path.check());
}

TEST(Planners, ImpossibleTargetEndsCleanlyWithReason)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    const std::string yaml = R"(world:
  collision_objects:
    - id: FarBall
      primitives:
        - {type: sphere, dimensions: [0.04]}
      primitive_poses:
        - {position: [2.5, 0.5, 0.8], orientation: [0, 0, 0, 1]}
ompl_grasp:
  base_pose: [0, 0, 0.5, 0]
  target: FarBall
  start: [0, -1.9, 0, 3.0, 0, 0, 0]
)";
    auto cfg = ompl_grasp_test::sceneConfig("shape_sphere");
    cfg.scene = ompl_grasp_test::writeTemp("farball.yaml", yaml);
    for (int k = 0; k < 2; ++k)
    {
        GraspProblem problem(cfg);
        auto &ss = problem.simpleSetup();
        if (k == 0)
            makePlanner<BiGraspRRT>(problem);
        else
            makePlanner<GraspRRT>(problem);
        // BiGraspRRT ends by itself (the goal region gives up after ~4100 evaluations), GraspRRT at the budget
        const auto status = ss.solve(iterationBudget(kBiGraspRRTBudget));
        EXPECT_NE(status, ompl::base::PlannerStatus::EXACT_SOLUTION);
        EXPECT_FALSE(problem.graspResult().valid);
        EXPECT_FALSE(problem.graspResult().reason.empty());
    }
}

namespace
{
    /** Delegates to the problem's checker and counts the checks (all threads). */
    class CountingChecker : public ompl::base::StateValidityChecker
    {
    public:
        CountingChecker(const ompl::base::SpaceInformationPtr &si, ompl::base::StateValidityCheckerPtr inner)
          : ompl::base::StateValidityChecker(si), inner_(std::move(inner))
        {
        }
        bool isValid(const ompl::base::State *state) const override
        {
            ++count;
            return inner_->isValid(state);
        }
        mutable std::atomic<long> count{0};

    private:
        ompl::base::StateValidityCheckerPtr inner_;
    };

    /** Runs \a planner with a termination condition that turns true at its \a fireAt-th evaluation (no clock) and
        reports the largest number of state checks between two consecutive evaluations, and the checks made
        after the condition turned true until solve() returned. */
    struct TerminationProbe
    {
        long maxChecksBetween = 0;
        long checksAfterFire = -1;  // -1: the planner finished before the condition turned true
        long evaluations = 0;
        ompl::base::PlannerStatus status;
    };

    TerminationProbe probeTermination(GraspProblem &problem, const ompl::base::PlannerPtr &planner, long fireAt)
    {
        auto &ss = problem.simpleSetup();
        auto counter = std::make_shared<CountingChecker>(ss.getSpaceInformation(), problem.validityChecker());
        ss.setStateValidityChecker(counter);
        ss.setPlanner(planner);
        ss.setup();
        TerminationProbe probe;
        long last = 0, fireCount = -1;
        ompl::base::PlannerTerminationCondition ptc([&] {
            const long c = counter->count.load();
            probe.maxChecksBetween = std::max(probe.maxChecksBetween, c - last);
            last = c;
            if (++probe.evaluations < fireAt)
                return false;
            if (fireCount < 0)
                fireCount = c;
            return true;
        });
        probe.status = planner->solve(ptc);
        if (fireCount >= 0)
            probe.checksAfterFire = counter->count.load() - fireCount;
        return probe;
    }

    /** States checked by one motion check of the planner's range (the largest step between two evaluations). */
    long checksPerRangeStep(GraspProblem &problem, double range)
    {
        auto si = problem.spaceInformation();
        return static_cast<long>(std::ceil(range / (si->getStateValidityCheckingResolution() *
                                                    si->getStateSpace()->getMaximumExtent()))) + 1;
    }
}  // namespace

TEST(Planners, GraspRRTStopsPromptlyWhenTerminated)
{
    // Box scene: GraspRRT's tree grows for long without a grasp (connect loop, approaches, hand closing all run).
    // Between two evaluations of the termination condition at most one range step (plus an approach step's
    // refinements) is checked, and once it is true solve() returns within one such step.
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    for (long fireAt : {200L, 3000L})
    {
        ompl::RNG::setSeed(11);
        GraspProblem problem(ompl_grasp_test::sceneConfig("motion_bench_maker/box"));
        auto planner = std::make_shared<GraspRRT>(problem.spaceInformation());
        planner->setGraspProbability(0.5);  // many approaches and hand closings
        const TerminationProbe probe = probeTermination(problem, planner, fireAt);
        const long step = checksPerRangeStep(problem, planner->getRange());
        EXPECT_LE(probe.maxChecksBetween, step + 50) << "fireAt " << fireAt;
        if (probe.status != ompl::base::PlannerStatus::EXACT_SOLUTION)
        {
            ASSERT_GE(probe.checksAfterFire, 0);
            EXPECT_LE(probe.checksAfterFire, step + 50) << "fireAt " << fireAt;
            EXPECT_LE(probe.evaluations, fireAt + 5);
        }
    }
}

TEST(Planners, BiGraspRRTStopsPromptlyWhenTerminated)
{
    // Fires during the first goal searches (findGrasp is interrupted through the same condition) and later
    // during tree growth.
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    for (long fireAt : {3L, 20L, 40L})
    {
        ompl::RNG::setSeed(12);
        GraspProblem problem(ompl_grasp_test::sceneConfig("motion_bench_maker/box"));
        auto planner = std::make_shared<BiGraspRRT>(problem.spaceInformation());
        const TerminationProbe probe = probeTermination(problem, planner, fireAt);
        const long step = checksPerRangeStep(problem, planner->getRange());
        EXPECT_LE(probe.maxChecksBetween, step + 50) << "fireAt " << fireAt;
        if (probe.checksAfterFire >= 0)
        {
            EXPECT_LE(probe.checksAfterFire, step + 50) << "fireAt " << fireAt;
            EXPECT_LE(probe.evaluations, fireAt + 5);
        }
    }
}
