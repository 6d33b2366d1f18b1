// Shape example: grasp a cylinder (scenes/shape_cylinder.yaml) with a stock OMPL planner (RRTConnect): the
// GraspGoalRegion the problem sets as goal samples grasps on demand, so any GoalSampleableRegion planner works.
// Cylinder rules: side grasps toward the axis, and grasps onto either cap.
// Usage: example_shape_cylinder [SOURCE_DIR]   (exit 0: grasp found, 1: none, 2: bad input)
#include <ompl/geometric/planners/rrt/RRTConnect.h>

#include "shape_example.h"

using namespace ompl_grasp;

int main(int argc, char **argv)
{
    examples::ShapeExample cylinder{"cylinder", "shape_cylinder.yaml"};
    cylinder.planner = [](const ompl::base::SpaceInformationPtr &si) {
        return std::make_shared<ompl::geometric::RRTConnect>(si);
    };
    cylinder.report = [](GraspProblem &problem, const GraspResult &grasp, int) {
        // what the goal region did while RRTConnect sampled it
        const GraspGoalStatistics stats = problem.goalRegion()->statistics();
        std::cout << "cylinder: grasp with " << grasp.contacts.size() << " contacts, quality " << grasp.quality
                  << "\n  goal region tried " << stats.attempts << " approaches (" << stats.found << " grasps, "
                  << stats.ikFailed << " IK failures, " << stats.graspRejected << " rejected), IK "
                  << stats.timeIk << " s, scoring " << stats.timeScoring << " s\n";
        return grasp.forceClosure;
    };
    return examples::runShapeExample(argc, argv, cylinder);
}
