// Shape example: grasp a cylinder (scenes/shape_cylinder.yaml) with a stock OMPL planner (RRTConnect): the
// GraspGoalRegion the problem sets as goal samples grasps on demand, so any GoalSampleableRegion planner works.
// Usage: example_shape_cylinder [SOURCE_DIR]   (exit 0: grasp found, 1: none, 2: bad input)
#include <iostream>
#include <memory>

#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <ompl_grasp/ompl_grasp.h>

int main(int argc, char **argv)
{
    const std::string root = argc > 1 ? argv[1] : OMPL_GRASP_DATA_DIR;
    ompl::RNG::setSeed(1);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    try
    {
        ompl_grasp::GraspProblem::Config cfg;
        cfg.robot = root + "/robots/wam7_bh280.urdf";
        cfg.scene = root + "/scenes/shape_cylinder.yaml";
        ompl_grasp::GraspProblem problem(cfg);

        auto &ss = problem.simpleSetup();
        ss.setPlanner(std::make_shared<ompl::geometric::RRTConnect>(problem.spaceInformation()));
        const bool solved = ss.solve(5.0) && ss.haveExactSolutionPath();
        const ompl_grasp::GraspResult grasp = problem.graspResult();
        const ompl_grasp::GraspGoalStatistics stats = problem.goalRegion()->statistics();
        if (!solved || !grasp.valid)
        {
            std::cerr << "cylinder: no grasp found: " << grasp.reason << "\n";
            return 1;
        }
        // Cylinder rules: side grasps toward the axis, and grasps onto either cap.
        std::cout << "cylinder: grasp with " << grasp.contacts.size() << " contacts, quality " << grasp.quality
                  << "\n  goal region tried " << stats.attempts << " approaches (" << stats.found << " grasps, "
                  << stats.ikFailed << " IK failures, " << stats.graspRejected << " rejected), IK "
                  << stats.timeIk << " s, scoring " << stats.timeScoring << " s\n";
        return grasp.forceClosure ? 0 : 1;
    }
    catch (const ompl_grasp::Error &e)
    {
        std::cerr << "error: " << e.what() << "\n";
        return 2;
    }
}
