// Adding GraspGoalRegion to an application that already plans for the arm with its own SimpleSetup and a stock
// planner: build the pieces by hand (RobotModel, Scene, CollisionScene, ArmStateSpace, ArmValidityChecker),
// then replace the joint-space goal by the goal region of grasps of one object. GraspProblem does the same.
// Usage: example_embed_in_existing_app [SOURCE_DIR]   (exit 0: grasp found, 1: none, 2: bad input)
#include <iostream>
#include <memory>

#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <ompl_grasp/ompl_grasp.h>

using namespace ompl_grasp;

int main(int argc, char **argv)
{
    const std::string root = argc > 1 ? argv[1] : OMPL_GRASP_DATA_DIR;
    ompl::RNG::setSeed(1);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    try
    {
        // --- the existing application: robot, obstacles, arm state space, validity checking, start state
        const Scene scene = loadScene(root + "/scenes/motion_bench_maker/table.yaml");
        RobotModelOptions robotOptions;
        robotOptions.X_WB = scene.basePose->toIsometry();  // X_WB: where the robot stands in the world
        RobotModelPtr model = RobotModel::fromUrdfFile(root + "/robots/wam7_bh280.urdf", robotOptions);
        auto collision = std::make_shared<CollisionScene>(model, scene.objects);
        auto space = std::make_shared<ArmStateSpace>(model);
        ompl::geometric::SimpleSetup ss(space);
        auto si = ss.getSpaceInformation();
        si->setStateValidityCheckingResolution(0.001);  // ~0.013 rad between checks
        auto checker = std::make_shared<ArmValidityChecker>(si, collision);
        ss.setStateValidityChecker(checker);
        ompl::base::ScopedState<> start(space);
        for (int i = 0; i < model->armDof(); ++i)
            start[i] = (*scene.start)[static_cast<std::size_t>(i)];
        ss.setStartState(start);

        // --- added: the goal is any force-closure grasp of "Can1"; the arm travels with the hand at spread 0
        auto region = std::make_shared<GraspGoalRegion>(si, collision, "Can1");
        checker->setHandConfiguration(region->graspChecker().hand().travelHand());
        ss.setGoal(region);
        ss.setPlanner(std::make_shared<ompl::geometric::RRTConnect>(si));  // any GoalSampleableRegion planner

        if (!ss.solve(5.0) || !ss.haveExactSolutionPath())
        {
            std::cerr << "no grasp found: " << region->failureReason() << "\n";
            return 1;
        }
        const auto &path = ss.getSolutionPath();
        Grasp grasp;  // the stored record of the grasp the path ends in
        if (!region->graspForState(ArmStateSpace::toArm(path.getState(path.getStateCount() - 1)), grasp))
            return 1;
        std::cout << "grasp of Can1: " << grasp.contacts.size() << " contacts, quality " << grasp.quality
                  << ", spread " << grasp.spread << " rad; path of " << path.getStateCount() << " states, "
                  << ss.getLastPlanComputationTime() << " s\n";
        return grasp.forceClosure ? 0 : 1;
    }
    catch (const Error &e)
    {
        std::cerr << "error: " << e.what() << "\n";
        return 2;
    }
}
